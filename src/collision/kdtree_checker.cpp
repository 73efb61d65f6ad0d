// The PCL kd-tree backend: exact nearest-point distance (the map's kd-tree) combined with the
// airborne below-surface rule (HeightField).
#include "collision/height_field.hpp"
#include "torrt/collision/collision_checker.hpp"

#include <algorithm>
#include <memory>
#include <optional>

namespace torrt {
namespace {

class KdTreeChecker final : public CollisionChecker {
 public:
  KdTreeChecker(MapPtr map, const CheckerOptions& opt) : map_(std::move(map)), opt_(opt) {
    opt_.validate();
    cspace_ = opt_.cspace.empty() ? map_->bounds() : opt_.cspace;
    min_advance_m_ = opt_.min_advance_ratio * opt_.safe_distance_m;
    if (opt_.map_kind == MapKind::Airborne) {
      const double cell = opt_.height_cell_m > 0 ? opt_.height_cell_m : std::max(0.05, opt_.safe_distance_m / 8.0);
      heights_.emplace(map_->points(), map_->bounds(), cell);
    }
  }

  double safeDistance() const override { return opt_.safe_distance_m; }
  const Aabb& cspace() const override { return cspace_; }
  MapKind mapKind() const override { return opt_.map_kind; }

  double clearance(const Vec3& p) const override {
    countClearance();
    // A hair below the float kd-tree answer, so rounding can never make it an overestimate.
    const double d3 = std::max(0.0, map_->nearestDistance(p) - 1e-5);
    if (!heights_) return d3;
    // dist(p, columns) = min(dist to points, horizontal dist to points at or above p.z)
    // (a point's column is vertically below it), and the grid gives a lower bound of the latter.
    return std::min(d3, heights_->horizontalDistanceAbove(p, d3));
  }

  bool belowSurface(const Vec3& p) const override { return heights_ && heights_->below(p); }

 private:
  MapPtr map_;
  CheckerOptions opt_;
  Aabb cspace_;
  std::optional<HeightField> heights_;
};

}  // namespace

CheckerPtr makeKdTreeChecker(MapPtr map, const CheckerOptions& options) {
  return std::make_shared<KdTreeChecker>(std::move(map), options);
}

}  // namespace torrt
