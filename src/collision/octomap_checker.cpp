// OctoMap backend: nearest occupied leaf by an expanding bounding-box search (no DynamicEDT3D
// in Debian's liboctomap-dev). See include/torrt/collision/octomap_checker.hpp.
#include "torrt/collision/octomap_checker.hpp"

#include "torrt/core/error.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace torrt {

void OctomapOptions::validate() const {
  if (!std::isfinite(resolution_m) || !(resolution_m > 0.0))
    throw InvalidArgument("resolution_m: " + std::to_string(resolution_m) + " must be > 0");
  if (!std::isfinite(search_cap_m) || search_cap_m < 0.0)
    throw InvalidArgument("search_cap_m: " + std::to_string(search_cap_m) + " must be >= 0");
}

namespace {

class OctomapBackend final : public DistanceBackend {
 public:
  /// Options already validated.
  OctomapBackend(const PointCloudMap& map, double safe_distance_m, const OctomapOptions& oopt)
      : safe_m_(safe_distance_m), oopt_(oopt), tree_(oopt.resolution_m) {
    cap_m_ = oopt_.search_cap_m > 0 ? oopt_.search_cap_m : 4.0 * safe_m_;
    // The octree's key range is +-32768 leaves around the origin: the map must fit.
    const double range = 32767.0 * oopt_.resolution_m;
    const Aabb& b = map.bounds();
    if (b.min_m.cwiseAbs().maxCoeff() >= range || b.max_m.cwiseAbs().maxCoeff() >= range)
      throw InvalidArgument("resolution_m: " + std::to_string(oopt_.resolution_m) + " is too fine for a map reaching " +
                            std::to_string(b.max_m.cwiseAbs().maxCoeff()) + " m");
    for (const auto& q : map.points()) tree_.updateNode(octomap::point3d(q.x(), q.y(), q.z()), true, true);
    tree_.updateInnerOccupancy();
    tree_.prune();
    // Leaf boxes can reach half a leaf beyond the points.
    bounds_ = Aabb(b.min_m - Vec3::Constant(oopt_.resolution_m), b.max_m + Vec3::Constant(oopt_.resolution_m));
  }

  double distanceBound(const Vec3& p, double reject_below) const override {
    (void)reject_below;
    return pointDistanceLowerBound(p);
  }
  std::size_t memoryBytes() const override { return tree_.memoryUsage(); }
  std::string name() const override { return "octomap"; }
  std::size_t leafCount() const { return tree_.getNumLeafNodes(); }

 private:
  // min over occupied leaves of |p - centre| - half diagonal, searched in growing boxes: a leaf
  // that does not meet the box of half-width r around p only holds points more than r away.
  double pointDistanceLowerBound(const Vec3& p) const {
    const Vec3 outside = (bounds_.min_m - p).cwiseMax(p - bounds_.max_m).cwiseMax(0.0);
    const double to_bounds = outside.norm();  // every point is inside bounds_
    if (to_bounds >= cap_m_) return to_bounds;
    double r = std::max({to_bounds + 2.0 * oopt_.resolution_m, safe_m_, 2.0 * oopt_.resolution_m});
    while (true) {
      r = std::min(r, cap_m_);
      // The box is a hair larger than r so float rounding of its corners cannot drop a leaf.
      const Vec3 lo = (p - Vec3::Constant(r + 1e-3)).cwiseMax(bounds_.min_m),
                 hi = (p + Vec3::Constant(r + 1e-3)).cwiseMin(bounds_.max_m);
      double best = std::numeric_limits<double>::infinity();
      if ((lo.array() <= hi.array()).all()) {
        const octomap::point3d olo(static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z()));
        const octomap::point3d ohi(static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z()));
        for (auto it = tree_.begin_leafs_bbx(olo, ohi), end = tree_.end_leafs_bbx(); it != end; ++it) {
          if (!tree_.isNodeOccupied(*it)) continue;
          const octomap::point3d c = it.getCoordinate();
          const double d = (Vec3(c.x(), c.y(), c.z()) - p).norm() - 0.5 * std::sqrt(3.0) * it.getSize();
          best = std::min(best, d);
        }
      }
      // Float coordinates of the leaf centres: keep a hair of margin.
      if (best <= r) return std::max(0.0, best - 1e-5);
      if (r >= cap_m_) return r;
      r *= 2.0;
    }
  }

  double safe_m_;
  OctomapOptions oopt_;
  octomap::OcTree tree_;
  Aabb bounds_;
  double cap_m_ = 0.0;
};

}  // namespace

std::shared_ptr<const OctomapChecker> makeOctomapChecker(MapPtr map, const CheckerOptions& options,
                                                         const OctomapOptions& octomap_options) {
  if (!map) throw InvalidArgument("map: null");
  options.validate();
  octomap_options.validate();
  auto tree = std::make_shared<const OctomapBackend>(*map, options.safe_distance_m, octomap_options);
  const std::size_t leaves = tree->leafCount();
  return std::make_shared<const OctomapChecker>(CollisionChecker(std::move(tree), options, std::move(map)), leaves,
                                                octomap_options.resolution_m);
}

}  // namespace torrt
