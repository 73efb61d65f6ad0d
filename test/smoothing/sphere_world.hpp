#pragma once
// An analytic collision checker for the smoothing tests: obstacles are balls, clearance is the
// exact distance to the nearest ball (a valid certified lower bound), so tests need no map.
#include "torrt/collision/collision_checker.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace torrt::test {

struct Ball {
  Vec3 center;
  double radius_m;
};

/// A solid axis-aligned box obstacle.
struct Block {
  Vec3 lo, hi;
};

class SphereWorldChecker final : public CollisionChecker {
 public:
  SphereWorldChecker(std::vector<Ball> balls, double safe_m, Aabb box, std::vector<Block> blocks = {})
      : balls_(std::move(balls)), blocks_(std::move(blocks)), safe_m_(safe_m), box_(std::move(box)) {
    min_advance_m_ = 0.01 * safe_m_;
  }
  double safeDistance() const override { return safe_m_; }
  const Aabb& cspace() const override { return box_; }
  MapKind mapKind() const override { return MapKind::Full3d; }
  double clearance(const Vec3& p) const override {
    countClearance();
    return exactDistance(p);
  }
  bool belowSurface(const Vec3&) const override { return false; }
  double exactDistance(const Vec3& p) const {
    double d = 1e6;  // "far": still a valid lower bound when there is no ball
    for (const auto& b : balls_) d = std::min(d, std::max(0.0, (p - b.center).norm() - b.radius_m));
    for (const auto& b : blocks_) {
      const Vec3 outside = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0);
      d = std::min(d, outside.norm());
    }
    return d;
  }

 private:
  std::vector<Ball> balls_;
  std::vector<Block> blocks_;
  double safe_m_;
  Aabb box_;
};

}  // namespace torrt::test
