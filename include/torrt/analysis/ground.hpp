#pragma once
// The ground around a point: where a crew takes off, and so the height a mission's relative
// altitudes are measured from (docs/missions.md "Home").
//
// Two rules, the first that applies:
//   * classified: points of the file's ground class (ASPRS 2) — the median height of those
//     within the first of 1, 2, 4, 8, 16 m (horizontally) that holds at least 3;
//   * estimated: the 2nd-percentile height of all points within the first of 16, 32, 64 m that
//     holds at least 16. A tree, a roof edge or a wall beside the point does not lift it: the
//     street or the ground under the canopy is in that circle. Over a roof or canopy wider than
//     32 m it finds the roof; then the crew names home (torrt_plan --home).
// An estimate that errs low makes the vehicle fly higher than planned, never lower.
#include "torrt/core/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace torrt {

struct GroundEstimate {
  bool found = false;
  double z_m = 0.0;         ///< the ground height (the frame of the points given)
  double radius_m = 0.0;    ///< the circle that held enough points
  std::size_t points = 0;   ///< the points in that circle
  std::string rule;         ///< "classified" or "estimated"
  std::string description;  ///< one line: the rule, the radius and the count
};

/// The classified rule over `ground` (points of the ground class only) around (x, y).
GroundEstimate classifiedGround(const std::vector<Vec3>& ground, double x, double y);
/// The estimated rule over every point of a map around (x, y).
GroundEstimate estimatedGround(const std::vector<Vec3f>& points, double x, double y);
/// The same around each of `xy` (x, y pairs), in one pass over the points for the first radius.
std::vector<GroundEstimate> estimatedGround(const std::vector<Vec3f>& points, const std::vector<Vec3>& xy);

}  // namespace torrt
