// The PCL kd-tree backend: exact nearest-point distance (the map's kd-tree) combined with the
// airborne below-surface rule (HeightField).
#include "collision/height_field.hpp"
#include "torrt/collision/collision_checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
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
    heights_ = HeightField::forChecker(*map_, opt_);
    if (heights_) heights_->prepareSurelyWithin(opt_.safe_distance_m);
    buildOccupancy();
  }

  double safeDistance() const override { return opt_.safe_distance_m; }
  const Aabb& cspace() const override { return cspace_; }
  MapKind mapKind() const override { return opt_.map_kind; }

  double clearance(const Vec3& p) const override {
    countClearance();
    // Fast rejections: a point in an occupied voxel is within h*sqrt(3) < S of the obstacle set,
    // and so is one under the surely-within height of its surface cell (airborne); 0 is then a
    // valid lower bound and no search is made (the latter catches 70 % of the pyramid's early
    // outs on AHN3 at one lookup each: -13 % planning time there).
    if (surelyBlocked(p)) return 0.0;
    // Airborne: the obstacle set is the union of the columns, and the surface pyramid bounds the
    // distance to it directly (within a cell diagonal), several times faster than the kd-tree;
    // it answers 0 as soon as the distance is surely below S.
    if (airborne()) return heights_->columnDistance(p, std::numeric_limits<double>::infinity(), opt_.safe_distance_m);
    return exactClearance(p);
  }

  double clearanceExact(const Vec3& p) const override {
    countClearance();
    return exactClearance(p);
  }

 private:
  bool airborne() const { return opt_.map_kind == MapKind::Airborne; }

  bool occupied(const Vec3& p) const {
    if (occ_.empty()) return false;
    // (The same index as buildOccupancy() gives a point: a product by 1/h. A point and a query
    // in one computed voxel lie in its closed box up to rounding, which the 0.1 % margin of h
    // covers.)
    const double fx = (p.x() - occ_origin_.x()) * occ_inv_h_, fy = (p.y() - occ_origin_.y()) * occ_inv_h_,
                 fz = (p.z() - occ_origin_.z()) * occ_inv_h_;
    if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx < occ_n_[0] && fy < occ_n_[1] && fz < occ_n_[2])) return false;
    const std::size_t i = static_cast<std::size_t>(fx), j = static_cast<std::size_t>(fy), k = static_cast<std::size_t>(fz);
    return occ_[(k * static_cast<std::size_t>(occ_n_[1]) + j) * static_cast<std::size_t>(occ_n_[0]) + i] != 0;
  }

  void buildOccupancy() {
    // Voxel edge h with h * sqrt(3) < S: any point of an occupied voxel is closer than S to the
    // obstacle inside it. Airborne: a voxel is occupied if a column passes through it.
    occ_h_ = opt_.safe_distance_m / std::sqrt(3.0) * 0.999;
    occ_inv_h_ = 1.0 / occ_h_;
    const Aabb& b = map_->bounds();
    occ_origin_ = b.min_m;
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      occ_n_[a] = static_cast<int>(std::floor(b.size()[a] / occ_h_)) + 1;
      cells *= occ_n_[a];
    }
    if (cells > 64e6) return;  // too fine for the map: go without the fast path
    occ_.assign(static_cast<std::size_t>(cells), 0);
    const std::size_t nx = static_cast<std::size_t>(occ_n_[0]), ny = static_cast<std::size_t>(occ_n_[1]);
    auto cell = [&](float v, int a) {  // occupied()'s index, clamped into the grid
      return static_cast<std::size_t>(
          std::clamp(static_cast<int>(std::floor((double(v) - occ_origin_[a]) * occ_inv_h_)), 0, occ_n_[a] - 1));
    };
    if (opt_.map_kind == MapKind::Full3d) {
      for (const auto& q : map_->points()) occ_[(cell(q.z(), 2) * ny + cell(q.y(), 1)) * nx + cell(q.x(), 0)] = 1;
      return;
    }
    std::vector<int> top(nx * ny, -1);  // highest voxel layer holding a point, per column
    for (const auto& q : map_->points()) {
      int& t = top[cell(q.y(), 1) * nx + cell(q.x(), 0)];
      t = std::max(t, static_cast<int>(cell(q.z(), 2)));
    }
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        for (int k = 0; k <= top[j * nx + i]; ++k) occ_[(static_cast<std::size_t>(k) * ny + j) * nx + i] = 1;
  }

  double exactClearance(const Vec3& p) const {
    // A hair below the float kd-tree answer, so rounding can never make it an overestimate.
    return withColumns(heights_, p, std::max(0.0, map_->nearestDistance(p) - 1e-5));
  }

 public:
  bool belowSurface(const Vec3& p) const override { return airborne() && heights_->below(p); }
  // The surface lookup first: a 2D grid, smaller and more often true than the voxels.
  bool surelyBlocked(const Vec3& p) const override { return (airborne() && heights_->surelyWithin(p)) || occupied(p); }

 private:
  MapPtr map_;
  CheckerOptions opt_;
  std::vector<std::uint8_t> occ_;
  Vec3 occ_origin_{Vec3::Zero()};
  double occ_h_ = 1.0, occ_inv_h_ = 1.0;
  int occ_n_[3] = {0, 0, 0};
  Aabb cspace_;
  std::optional<HeightField> heights_;  // airborne maps only
};

}  // namespace

CheckerPtr makeKdTreeChecker(MapPtr map, const CheckerOptions& options) {
  return std::make_shared<KdTreeChecker>(std::move(map), options);
}

}  // namespace torrt
