#pragma once
// A fast rejection for search backends: a voxel grid of edge h with h sqrt(3) < S over the map
// bounds marks the voxels holding an obstacle (a map point, or on airborne maps a column passing
// through it). Any point of a marked voxel is closer than S to the obstacle inside it.
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstdint>
#include <vector>

namespace torrt {

class OccupancyVoxels {
 public:
  /// Marks the voxels of `map` for safe distance s; stays empty (occupied() always false) when
  /// the grid would be too fine for the map (more than 64 M voxels).
  OccupancyVoxels(const PointCloudMap& map, MapKind kind, double s);

  /// True only if p lies in a marked voxel (certainly closer than S to the obstacle set).
  bool occupied(const Vec3& p) const {
    if (occ_.empty()) return false;
    // (The same index as the constructor gives a point: a product by 1/h. A point and a query
    // in one computed voxel lie in its closed box up to rounding, which the 0.1 % margin of h
    // covers.)
    const double fx = (p.x() - origin_.x()) * inv_h_, fy = (p.y() - origin_.y()) * inv_h_,
                 fz = (p.z() - origin_.z()) * inv_h_;
    if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx < n_[0] && fy < n_[1] && fz < n_[2])) return false;
    const std::size_t i = static_cast<std::size_t>(fx), j = static_cast<std::size_t>(fy),
                      k = static_cast<std::size_t>(fz);
    return occ_[(k * static_cast<std::size_t>(n_[1]) + j) * static_cast<std::size_t>(n_[0]) + i] != 0;
  }

 private:
  std::vector<std::uint8_t> occ_;
  Vec3 origin_{Vec3::Zero()};
  double inv_h_ = 1.0;
  int n_[3] = {0, 0, 0};
};

}  // namespace torrt
