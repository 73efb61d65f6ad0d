#include "collision/occupancy_voxels.hpp"

#include <algorithm>
#include <cmath>

namespace torrt {

OccupancyVoxels::OccupancyVoxels(const PointCloudMap& map, MapKind kind, double s) {
  // Voxel edge h with h * sqrt(3) < S: any point of an occupied voxel is closer than S to the
  // obstacle inside it. Airborne: a voxel is occupied if a column passes through it.
  const double h = s / std::sqrt(3.0) * 0.999;
  inv_h_ = 1.0 / h;
  const Aabb& b = map.bounds();
  origin_ = b.min_m;
  double cells = 1;
  for (int a = 0; a < 3; ++a) {
    n_[a] = static_cast<int>(std::floor(b.size()[a] / h)) + 1;
    cells *= n_[a];
  }
  if (cells > 64e6) return;  // too fine for the map: go without the fast path
  occ_.assign(static_cast<std::size_t>(cells), 0);
  const std::size_t nx = static_cast<std::size_t>(n_[0]), ny = static_cast<std::size_t>(n_[1]);
  auto cell = [&](float v, int a) {  // occupied()'s index, clamped into the grid
    const double q = (double(v) - origin_[a]) * inv_h_;  // >= 0 inside the bounds: the integer part is the floor
    return static_cast<std::size_t>(q >= 0.0 ? std::min(static_cast<int>(q), n_[a] - 1) : 0);
  };
  if (kind == MapKind::Full3d) {
    for (const auto& q : map.points()) occ_[(cell(q.z(), 2) * ny + cell(q.y(), 1)) * nx + cell(q.x(), 0)] = 1;
    return;
  }
  std::vector<int> top(nx * ny, -1);  // highest voxel layer holding a point, per column
  for (const auto& q : map.points()) {
    int& t = top[cell(q.y(), 1) * nx + cell(q.x(), 0)];
    t = std::max(t, static_cast<int>(cell(q.z(), 2)));
  }
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      for (int k = 0; k <= top[j * nx + i]; ++k) occ_[(static_cast<std::size_t>(k) * ny + j) * nx + i] = 1;
}

}  // namespace torrt
