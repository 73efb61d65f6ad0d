#pragma once
// The clearance a report states: the exact distance from a continuous polyline (a path, or a
// flown or sampled trajectory joined by straight lines) to the map's obstacle set, under the
// map's rule: the points (Full3d), or the points together with the vertical column below each of
// them (Airborne). Closed form per segment and point, over a local index of the points near the
// polyline, so it is neither the certification's early-out lower bound (which answers 0 as soon
// as a point is closer than S) nor a minimum over samples.
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <cstddef>
#include <memory>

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

struct TrajectoryClearance {
  double clearance_m = 0.0;    ///< a lower bound, at most 2 chord_bound_m below the exact clearance
  double t_s = 0.0;            ///< when the minimum occurs (at a chord's closest point)
  Vec3 at{Vec3::Zero()};       ///< where (the map's local frame)
  double chord_bound_m = 0.0;  ///< max |a| dt^2 / 8: how far a chord can stray from the curve
};

/// An index of the map's points that can come within cap_m of `region` (the points near a
/// corridor, or the C-space box), answering clearance queries for any polyline or trajectory that
/// lies in the region: build it once for several reports on one map. It reads the map again when
/// a query reaches past 16 m, so the map must outlive it. Queries are const and thread-safe. A
/// query outside the region throws InvalidArgument (its answer could miss points).
class ClearanceIndex {
 public:
  ClearanceIndex(const PointCloudMap& map, MapKind kind, const Aabb& region, double cap_m = 100.0);
  ~ClearanceIndex();
  ClearanceIndex(ClearanceIndex&&) noexcept;
  ClearanceIndex& operator=(ClearanceIndex&&) noexcept;

  PathClearance path(const Path& path) const;
  TrajectoryClearance trajectory(const Trajectory& trajectory, double max_accel_mps2, double dt_s = 0.01) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Clearance of a trajectory: pathClearance of the chords between its samples every dt_s, less
/// max_accel_mps2 dt^2 / 8, the most a C^2 curve with |a| <= max_accel_mps2 strays from a chord
/// (at 100 Hz and 3 m/s^2 that is 0.04 mm). Never above the truth. An empty trajectory throws
/// InvalidArgument.
TrajectoryClearance trajectoryClearance(const PointCloudMap& map, MapKind kind, const Trajectory& trajectory,
                                        double max_accel_mps2, double dt_s = 0.01, double cap_m = 100.0);

}  // namespace torrt
