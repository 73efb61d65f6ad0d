#pragma once
// How close a simulated flight came to the map: its logged samples as polylines (the path flown
// and the reference it tracked), what of them lies beyond what the map knows, and the flown
// path's exact clearance under the map's rule (analysis/path_clearance.hpp), with when it was
// closest. torrt_fly, the flight check and the Python bindings all measure flights with it.
#include "torrt/analysis/path_clearance.hpp"
#include "torrt/core/types.hpp"
#include "torrt/sim/simulator.hpp"

#include <vector>

namespace torrt {

/// A flight's logged samples in the map's local frame.
struct FlownPath {
  Path flown;                             ///< the plant's positions, one per logged sample
  Path planned;                           ///< the reference's positions at the same times
  std::vector<double> t_s;                ///< the samples' times
  std::size_t samples_outside_map = 0;    ///< flown samples beyond the footprint in x or y: clearance unknown there
  std::size_t samples_above_ceiling = 0;  ///< flown samples above the ceiling
  double max_above_ceiling_m = 0.0;
  Aabb flown_box, planned_box;  ///< the boxes of the two polylines
};

/// The log's positions plus `to_local` (the log's frame to the map's local frame), counted against
/// the horizontal `footprint` the map knows and the C-space top `ceiling_z_m` (both local).
FlownPath flownPath(const std::vector<FlightSample>& log, const Vec3& to_local, const Aabb& footprint,
                    double ceiling_z_m);

struct FlownClearance {
  PathClearance flown;  ///< exact clearance of the flown polyline
  double t_s = 0.0;     ///< when it was closest (interpolated along the closest segment)
};

/// The polyline `flown` (at least one sample, logged at times t_s) against `truth`, an index
/// whose region holds it.
FlownClearance measureFlight(const ClearanceIndex& truth, const Path& flown, const std::vector<double>& t_s);

}  // namespace torrt
