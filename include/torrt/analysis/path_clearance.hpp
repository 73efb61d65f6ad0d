#pragma once
// The clearance a report states: the exact distance from a continuous polyline (a path, or a
// flown or sampled trajectory joined by straight lines) to the map's obstacle set, under the
// map's rule: the points (Full3d), or the points together with the vertical column below each of
// them (Airborne). Closed form per segment and point, over a local index of the points near the
// polyline, so it is neither the certification's early-out lower bound (which answers 0 as soon
// as a point is closer than S) nor a minimum over samples.
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstddef>

namespace torrt {

struct PathClearance {
  double clearance_m = 0.0;     ///< exact minimum distance, or cap_m if nothing is closer than cap_m
  bool capped = false;          ///< nothing within cap_m of the polyline
  std::size_t segment = 0;      ///< segment i = [path[i], path[i+1]] where the minimum is (0 for one point)
  double fraction = 0.0;        ///< where along that segment, in [0, 1]
  Vec3 at{Vec3::Zero()};        ///< the closest point of the polyline (the path's frame)
  Vec3 obstacle{Vec3::Zero()};  ///< the closest point of the obstacle set (a map point, or on its column)
};

/// Exact clearance of the polyline `path` (in the map's local frame) from the map's obstacle set.
/// Points farther than cap_m from every vertex's box are never looked at; the answer is then
/// cap_m and `capped`. An empty path throws InvalidArgument; so does a non-finite coordinate or
/// cap_m <= 0. Thread-safe (reads the immutable map only).
PathClearance pathClearance(const PointCloudMap& map, MapKind kind, const Path& path, double cap_m = 100.0);

}  // namespace torrt
