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

/// A certified bracket of the minimum clearance along a polyline (see bruteClearanceBracket).
struct ClearanceBracket {
  double lower;  ///< <= the exact minimum (1-Lipschitz bound over every sampled interval)
  double upper;  ///< >= the exact minimum (the least sample: a point of the path at that clearance)
};

/// The exact minimum brute-force clearance along a polyline, bracketed without trusting any
/// sampling density: the path is sampled every 0.1 m, then every interval between neighbouring
/// samples a and b (length L) whose 1-Lipschitz bound (c(a) + c(b) - L) / 2 is below
/// min(upper, floor_m) - tol_m is bisected, until none is. So lower <= exact minimum <= upper,
/// and lower >= min(exact minimum, floor_m) - tol_m: asserting lower >= S - tol_m proves the path
/// keeps S - tol_m and fails on any path that comes closer than S. Clearances are capped at cap_m
/// (as bruteMinClearance); floor_m must be below it. Multi-threaded.
ClearanceBracket bruteClearanceBracket(const std::vector<Vec3f>& points, MapKind kind, const Path& path, double floor_m,
                                       double tol_m, double cap_m = 1e9);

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
