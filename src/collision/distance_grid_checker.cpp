// Distance-grid backend: occupancy grid + exact squared Euclidean distance transform
// (Felzenszwalb & Huttenlocher's lower envelope of parabolas, one axis at a time).
// See include/torrt/collision/distance_grid_checker.hpp.
#include "torrt/collision/distance_grid_checker.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace torrt {

void DistanceGridOptions::validate() const {
  if (!std::isfinite(cell_m) || cell_m < 0.0)
    throw InvalidArgument("cell_m: " + std::to_string(cell_m) + " must be >= 0 (0 = auto)");
  if (max_cells == 0) throw InvalidArgument("max_cells: must be > 0");
}

namespace {

/// 1-D squared distance transform of f (n samples, unit spacing) into d; v and z are scratch.
void transform1d(const float* f, std::size_t stride, int n, float* d, std::vector<int>& v, std::vector<double>& z,
                 std::vector<float>& tmp) {
  const double inf = std::numeric_limits<double>::infinity();
  tmp.resize(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) tmp[static_cast<std::size_t>(q)] = f[static_cast<std::size_t>(q) * stride];
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = tmp[static_cast<std::size_t>(q)];
    if (!std::isfinite(fq)) continue;
    double s = -inf;
    while (k >= 0) {
      const int vk = v[static_cast<std::size_t>(k)];
      s = ((fq + double(q) * q) - (tmp[static_cast<std::size_t>(vk)] + double(vk) * vk)) / (2.0 * (q - vk));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -inf : s;
    z[static_cast<std::size_t>(k) + 1] = inf;
  }
  if (k < 0) {  // nothing finite on this line
    for (int q = 0; q < n; ++q) d[static_cast<std::size_t>(q) * stride] = std::numeric_limits<float>::infinity();
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int vj = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q) * stride] =
        static_cast<float>(double(q - vj) * (q - vj) + tmp[static_cast<std::size_t>(vj)]);
  }
}

class DistanceGrid final : public DistanceBackend {
 public:
  /// Options already validated.
  DistanceGrid(MapPtr map, double safe_distance_m, const DistanceGridOptions& gopt) : map_(std::move(map)) {
    h_ = gopt.cell_m > 0 ? gopt.cell_m : safe_distance_m / 6.0;
    const Aabb& b = map_->bounds();
    origin_ = b.min_m - Vec3::Constant(h_);  // one cell of padding on every side
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      n_[a] = static_cast<int>(std::ceil((b.size()[a] + 2 * h_) / h_)) + 1;
      cells *= n_[a];
    }
    if (cells > double(gopt.max_cells))
      throw InvalidArgument("cell_m: " + std::to_string(h_) + " gives " +
                            std::to_string(static_cast<long long>(cells)) + " cells, above max_cells " +
                            std::to_string(gopt.max_cells));
    const float inf = std::numeric_limits<float>::infinity();
    dist_.assign(static_cast<std::size_t>(cells), inf);
    for (const auto& q : map_->points()) dist_[index(cellOf(q.cast<double>()))] = 0.0f;
    // Separable transform: x lines, then y, then z (squared distances in cell units).
    std::vector<int> v;
    std::vector<double> z;
    std::vector<float> tmp;
    const std::size_t nx = static_cast<std::size_t>(n_[0]), ny = static_cast<std::size_t>(n_[1]),
                      nz = static_cast<std::size_t>(n_[2]);
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j) {
        float* line = &dist_[(k * ny + j) * nx];
        transform1d(line, 1, n_[0], line, v, z, tmp);
      }
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t i = 0; i < nx; ++i) {
        float* line = &dist_[k * ny * nx + i];
        transform1d(line, nx, n_[1], line, v, z, tmp);
      }
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        float* line = &dist_[j * nx + i];
        transform1d(line, nx * ny, n_[2], line, v, z, tmp);
      }
    for (auto& d : dist_) d = std::sqrt(d) * static_cast<float>(h_);  // metres between centres
    grid_box_ = Aabb(origin_, origin_ + Vec3(n_[0], n_[1], n_[2]) * h_);
  }

  double distanceBound(const Vec3& p, double reject_below) const override {
    (void)reject_below;
    return pointDistanceLowerBound(p);
  }
  std::size_t memoryBytes() const override { return dist_.size() * sizeof(float); }
  std::string name() const override { return "distance grid"; }
  double cellSize() const { return h_; }

 private:
  struct Cell {
    int i, j, k;
  };
  Cell cellOf(const Vec3& p) const {
    auto c = [&](int a) { return std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / h_)), 0, n_[a] - 1); };
    return {c(0), c(1), c(2)};
  }
  std::size_t index(const Cell& c) const {
    return (static_cast<std::size_t>(c.k) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(c.j)) *
               static_cast<std::size_t>(n_[0]) +
           static_cast<std::size_t>(c.i);
  }

  double pointDistanceLowerBound(const Vec3& p) const {
    // Outside the grid: Lipschitz from the nearest grid point, and the distance to the map box.
    const Vec3 clamped = p.cwiseMax(grid_box_.min_m).cwiseMin(grid_box_.max_m - Vec3::Constant(1e-9));
    const double away = (p - clamped).norm();
    const Aabb& b = map_->bounds();
    const double to_bounds = (b.min_m - p).cwiseMax(p - b.max_m).cwiseMax(0.0).norm();
    const Cell c = cellOf(clamped);
    const double e = dist_[index(c)];
    const Vec3 centre = origin_ + (Vec3(c.i, c.j, c.k) + Vec3::Constant(0.5)) * h_;
    // |p - q| >= e(c) - |p - c| - h sqrt(3)/2 for every map point q (it lies within half a cell
    // diagonal of its occupied centre); the float grid gets a hair of margin.
    const double in_grid = e - (clamped - centre).norm() - 0.5 * h_ * std::sqrt(3.0) - 1e-4 - away;
    return std::max({0.0, in_grid, to_bounds});
  }

  MapPtr map_;
  Aabb grid_box_;
  Vec3 origin_{Vec3::Zero()};
  double h_ = 1.0;
  int n_[3] = {0, 0, 0};
  std::vector<float> dist_;
};

}  // namespace

std::shared_ptr<const DistanceGridChecker> makeDistanceGridChecker(MapPtr map, const CheckerOptions& options,
                                                                   const DistanceGridOptions& grid_options) {
  if (!map) throw InvalidArgument("map: null");
  options.validate();
  grid_options.validate();
  auto grid = std::make_shared<const DistanceGrid>(map, options.safe_distance_m, grid_options);
  const double cell = grid->cellSize();
  return std::make_shared<const DistanceGridChecker>(CollisionChecker(std::move(grid), options, std::move(map)), cell);
}

}  // namespace torrt
