#pragma once
// The obstacle model behind a CollisionChecker: a certified lower bound on the distance from a
// query point to the map points. The kd-tree, distance-grid and OctoMap backends implement it;
// so can a user (an analytic world in a test, a custom map representation). The checker adds
// everything else: the C-space box, the airborne column rule, the safe distance, the segment
// march, the counters.
//
// The contract: every answer is <= the true distance to the obstacles (never an overestimate),
// and all methods are const and safe to call from several threads at once.
#include "torrt/core/types.hpp"

#include <cstddef>
#include <string>

namespace torrt {

/// How expensive one distanceBound() is; it decides how the checker combines the backend with the
/// airborne column rule (see CollisionChecker::clearance).
enum class BackendCost {
  Lookup,  ///< O(1)-ish (a grid read): asked on every query, its answer min'd with the columns'
  Search,  ///< a tree search: the checker answers from its own one-lookup rejections first and, on
           ///< airborne maps, from the column pyramid alone (it bounds the points too)
};

class DistanceBackend {
 public:
  virtual ~DistanceBackend() = default;

  /// Lower bound on the distance from p to the obstacles [m]. May answer any value below
  /// `reject_below` (typically 0) once it knows the distance is below it, and may be capped at a
  /// large value (still a lower bound).
  virtual double distanceBound(const Vec3& p, double reject_below) const = 0;
  /// The tightest lower bound the backend has, without early outs (reports, error messages).
  virtual double tightestBound(const Vec3& p) const { return distanceBound(p, 0.0); }
  /// A cheap test (a lookup, no search) that is true only where p is certainly closer than
  /// `s` to the obstacles; false says nothing.
  virtual bool surelyBlocked(const Vec3& p, double s) const {
    (void)p;
    (void)s;
    return false;
  }
  virtual BackendCost cost() const { return BackendCost::Lookup; }
  /// The backend's own storage [bytes] (0 when it only borrows the map's structures).
  virtual std::size_t memoryBytes() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace torrt
