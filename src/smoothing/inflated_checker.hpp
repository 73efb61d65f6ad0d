#pragma once
// Internal: a view of a checker with a larger safe distance S + margin. Used to certify shortcuts
// and waypoint insertions with room to spare, so a smooth curve near them can still be certified.
#include "torrt/collision/collision_checker.hpp"

namespace torrt::detail {

class InflatedChecker final : public CollisionChecker {
 public:
  InflatedChecker(const CollisionChecker& base, double margin_m)
      : base_(base), safe_m_(base.safeDistance() + margin_m) {
    min_advance_m_ = 0.01 * safe_m_;  // as the kd-tree backend's default ratio
  }
  double safeDistance() const override { return safe_m_; }
  const Aabb& cspace() const override { return base_.cspace(); }
  MapKind mapKind() const override { return base_.mapKind(); }
  double clearance(const Vec3& p) const override { return base_.clearance(p); }
  bool belowSurface(const Vec3& p) const override { return base_.belowSurface(p); }

 private:
  const CollisionChecker& base_;
  double safe_m_;
};

}  // namespace torrt::detail
