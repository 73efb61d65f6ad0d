#pragma once
// Brute-force oracles: independent of the code under test (no kd-tree, no height grid).
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <vector>

namespace torrt::test {

/// Exact distance from p to the obstacle set by scanning every point: the points themselves
/// (Full3d), or the points with the vertical column below each (Airborne).
double bruteClearance(const std::vector<Vec3f>& points, MapKind kind, const Vec3& p);

/// Minimum brute-force clearance along a polyline, sampled every `spacing_m` (and at vertices).
/// Multi-threaded over samples; only points within reach of the polyline's box are scanned.
double bruteMinClearance(const std::vector<Vec3f>& points, MapKind kind, const Path& path, double spacing_m);

}  // namespace torrt::test
