#pragma once
// An analytic obstacle model for the smoothing tests: obstacles are balls and boxes, the bound is
// the exact distance to the nearest one (a valid certified lower bound), so tests need no map.
#include "torrt/collision/collision_checker.hpp"

#include <algorithm>
#include <limits>
#include <memory>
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

class SphereWorld final : public DistanceBackend {
 public:
  SphereWorld(std::vector<Ball> balls, std::vector<Block> blocks)
      : balls_(std::move(balls)), blocks_(std::move(blocks)) {}
  double distanceBound(const Vec3& p, double) const override { return exactDistance(p); }
  std::size_t memoryBytes() const override { return 0; }
  std::string name() const override { return "sphere world"; }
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
};

/// Full3d checker options for safe distance `safe_m` in `box`.
inline CheckerOptions sphereWorldOptions(double safe_m, Aabb box) {
  CheckerOptions o;
  o.safe_distance_m = safe_m;
  o.map_kind = MapKind::Full3d;
  o.cspace = std::move(box);
  return o;
}

/// A checker over a SphereWorld that also answers the exact distance (for the tests' oracles).
class SphereWorldChecker final : public CollisionChecker {
 public:
  SphereWorldChecker(std::vector<Ball> balls, double safe_m, Aabb box, std::vector<Block> blocks = {})
      : CollisionChecker(std::make_shared<const SphereWorld>(std::move(balls), std::move(blocks)),
                         sphereWorldOptions(safe_m, std::move(box))) {}
  double exactDistance(const Vec3& p) const { return static_cast<const SphereWorld&>(backend()).exactDistance(p); }
};

}  // namespace torrt::test
