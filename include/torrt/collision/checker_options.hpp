#pragma once
// From a map analysis to the collision checker's options: the one recipe every app and benchmark
// uses, so a checker always certifies with the S, map kind and C-space the analysis derived.
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"

namespace torrt {

/// CheckerOptions with safe_distance_m = analysis.safe_distance_m, map_kind = analysis.map_kind and
/// cspace = analysis.cspace; every other field keeps its default. Meaningful only when analysis.ok.
CheckerOptions checkerOptions(const MapAnalysis& analysis);

}  // namespace torrt
