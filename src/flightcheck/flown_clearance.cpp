#include "torrt/flightcheck/flown_clearance.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>

namespace torrt {

FlownPath flownPath(const std::vector<FlightSample>& log, const Vec3& to_local, const Aabb& footprint,
                    double ceiling_z_m) {
  FlownPath f;
  f.flown.reserve(log.size());
  f.planned.reserve(log.size());
  f.t_s.reserve(log.size());
  for (const FlightSample& s : log) {
    const Vec3 p = s.state.p_w_m + to_local, q = s.desired.p_w_m + to_local;
    f.flown.push_back(p);
    f.planned.push_back(q);
    f.t_s.push_back(s.t_s);
    f.flown_box.extend(p);
    f.planned_box.extend(q);
    // Beyond the scan's footprint nothing is known: not "safe", unknown.
    if (p.x() < footprint.min_m.x() || p.x() > footprint.max_m.x() || p.y() < footprint.min_m.y() ||
        p.y() > footprint.max_m.y())
      ++f.samples_outside_map;
    if (p.z() > ceiling_z_m) {
      ++f.samples_above_ceiling;
      f.max_above_ceiling_m = std::max(f.max_above_ceiling_m, p.z() - ceiling_z_m);
    }
  }
  return f;
}

FlownClearance measureFlight(const ClearanceIndex& truth, const Path& flown, const std::vector<double>& t_s) {
  if (flown.empty() || t_s.size() != flown.size())
    throw InvalidArgument("measureFlight: " + std::to_string(flown.size()) + " samples and " +
                          std::to_string(t_s.size()) + " times (at least one sample, a time each)");
  FlownClearance out;
  out.flown = truth.path(flown);
  const std::size_t i = out.flown.segment, j = std::min(i + 1, t_s.size() - 1);
  out.t_s = t_s[i] + out.flown.fraction * (t_s[j] - t_s[i]);
  return out;
}

}  // namespace torrt
