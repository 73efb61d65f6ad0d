#pragma once
// Internal: certifying a waypoint polyline edge by edge with plain checkSegment calls.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"

#include <limits>
#include <string>

namespace torrt::detail {

struct PolylineCertificate {
  bool free = true;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  Path refined;  ///< the same polyline, every edge certified by one plain checkSegment call
  std::string why;
};

/// clearance() is a lower bound that may be more conservative at some points than at others, so a
/// segment certified by one marching (e.g. the inflated shortcut check) can fail another's query
/// points. A segment whose two halves are certified is certified too: a failing edge is bisected
/// (up to 6 levels) and the midpoints become vertices of `refined`, so that every edge of the
/// returned path passes a plain checkSegment (callers re-check it that way).
PolylineCertificate certifyPolyline(const Path& path, const CollisionChecker& checker);

/// The path without consecutive repeated points (closer than 1e-9 m).
Path dropRepeats(const Path& path);

}  // namespace torrt::detail
