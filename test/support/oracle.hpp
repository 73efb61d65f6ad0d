#pragma once
// Brute-force oracles: independent of the code under test (no kd-tree, no height grid).
#include "torrt/core/types.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <vector>

namespace torrt::test {

/// Exact distance from p to the obstacle set by scanning every point: the points themselves
/// (Full3d), or the points with the vertical column below each (Airborne).
double bruteClearance(const std::vector<Vec3f>& points, MapKind kind, const Vec3& p);

/// Minimum brute-force clearance along a polyline, sampled every `spacing_m` (and at vertices).
/// Multi-threaded over samples. Only points within `cap_m` horizontally of a sample are scanned
/// (a plain box filter, then a 2-D bucket grid with cells of at least cap_m), so the answer is
/// exact when below cap_m and cap_m otherwise.
double bruteMinClearance(const std::vector<Vec3f>& points, MapKind kind, const Path& path, double spacing_m,
                         double cap_m = 1e9);

}  // namespace torrt::test

namespace torrt::test {
/// The paper-adapted campus map (generated once per process, shared).
MapPtr campusMap();
/// The campus analysis' S and C-space as checker options (airborne; computed once per process).
const CheckerOptions& campusOptions();
/// The kd-tree checker on the campus with campusOptions() (built once per process).
CheckerPtr campusChecker();
/// A real map loaded once per process by file name in the data folder (nullptr if absent).
MapPtr realMap(const std::string& name);
}  // namespace torrt::test
