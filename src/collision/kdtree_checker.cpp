// The PCL kd-tree backend: the exact nearest-point distance from the map's kd-tree.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/error.hpp"

#include <algorithm>
#include <memory>

namespace torrt {
namespace {

class KdTreeBackend final : public DistanceBackend {
 public:
  explicit KdTreeBackend(MapPtr map) : map_(std::move(map)) {}

  double distanceBound(const Vec3& p, double reject_below) const override {
    (void)reject_below;
    // A hair below the float kd-tree answer, so rounding can never make it an overestimate.
    return std::max(0.0, map_->nearestDistance(p) - 1e-5);
  }
  BackendCost cost() const override { return BackendCost::Search; }
  std::size_t memoryBytes() const override { return 0; }  // the kd-tree is the map's
  std::string name() const override { return "kdtree"; }

 private:
  MapPtr map_;
};

}  // namespace

CheckerPtr makeKdTreeChecker(MapPtr map, const CheckerOptions& options) {
  if (!map) throw InvalidArgument("map: null");
  auto backend = std::make_shared<KdTreeBackend>(map);
  return std::make_shared<const CollisionChecker>(std::move(backend), options, std::move(map));
}

}  // namespace torrt
