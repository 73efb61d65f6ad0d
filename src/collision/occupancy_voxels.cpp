#include "collision/occupancy_voxels.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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
  // occupied()'s index, clamped into the grid; a copy of the grid's fields, so that they stay in
  // registers beside the stores into int columns.
  const auto cell = [o = origin_, inv = inv_h_, n = Eigen::Vector3i(n_[0], n_[1], n_[2])](float v, int a) {
    const double q = (double(v) - o[a]) * inv;  // >= 0 inside the bounds: the integer part is the floor
    return static_cast<std::size_t>(q >= 0.0 ? std::min(static_cast<int>(q), n[a] - 1) : 0);
  };
  if (kind == MapKind::Full3d) {
    for (const auto& q : map.points()) occ_[(cell(q.z(), 2) * ny + cell(q.y(), 1)) * nx + cell(q.x(), 0)] = 1;
    return;
  }
  // The highest voxel layer holding a point, per column: each thread over its share of the
  // points into its own columns, merged by max; then each thread fills its share of the rows.
  const std::vector<Vec3f>& pts = map.points();
  const unsigned threads = detail::passThreads(pts.size(), 1000000);
  std::vector<int> top(nx * ny, -1);
  detail::maxOverShares(top, -1, pts.size(), threads, [&](std::vector<int>& tops, std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      const Vec3f& q = pts[k];
      int& c = tops[cell(q.y(), 1) * nx + cell(q.x(), 0)];
      c = std::max(c, static_cast<int>(cell(q.z(), 2)));
    }
  });
  detail::runThreads(threads, [&](unsigned t) {
    const detail::Share rows = detail::shareOf(ny, t, threads);
    for (std::size_t j = rows.lo; j < rows.hi; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        for (int k = 0; k <= top[j * nx + i]; ++k) occ_[(static_cast<std::size_t>(k) * ny + j) * nx + i] = 1;
  });
}

}  // namespace torrt
