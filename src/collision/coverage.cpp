// The scan's coverage and its holes (collision/coverage.hpp).
#include "torrt/collision/coverage.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace torrt {

void CoverageOptions::validate() const {
  if (!std::isfinite(max_gap_m) || !(max_gap_m > 0.0))
    throw InvalidArgument("CoverageOptions::max_gap_m: " + std::to_string(max_gap_m) + " must be > 0");
  if (!std::isfinite(cell_m) || cell_m < 0.0 || (cell_m > 0.0 && cell_m > max_gap_m))
    throw InvalidArgument("CoverageOptions::cell_m: " + std::to_string(cell_m) + " must be in [0, max_gap_m]");
}

CoverageReport findCoverageHoles(const std::vector<Vec3f>& points, const CoverageOptions& options) {
  options.validate();
  CoverageReport r;
  r.max_gap_m = options.max_gap_m;
  r.cell_m = options.cell_m > 0.0 ? options.cell_m : options.max_gap_m / 8.0;
  if (points.empty()) return r;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Vec3f& p : points) {
    x0 = std::min(x0, double(p.x()));
    x1 = std::max(x1, double(p.x()));
    y0 = std::min(y0, double(p.y()));
    y1 = std::max(y1, double(p.y()));
  }
  const double c = r.cell_m;
  // The cells tile the box exactly: the last row and column may be narrower than c.
  const std::size_t nx = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((x1 - x0) / c)));
  const std::size_t ny = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((y1 - y0) / c)));
  constexpr std::size_t kMaxCells = std::size_t(1) << 28;
  if (nx > kMaxCells / ny)
    throw InvalidArgument("coverage: the map's box (" + std::to_string(x1 - x0) + " x " + std::to_string(y1 - y0) +
                          " m) needs more than 2^28 cells of " + std::to_string(c) + " m: raise max_gap_m");
  r.cells_x = nx;
  r.cells_y = ny;
  std::vector<std::uint8_t> occupied(nx * ny, 0);
  for (const Vec3f& p : points) {
    const std::size_t i = std::min(nx - 1, static_cast<std::size_t>((double(p.x()) - x0) / c));
    const std::size_t j = std::min(ny - 1, static_cast<std::size_t>((double(p.y()) - y0) / c));
    occupied[j * nx + i] = 1;
  }
  for (std::uint8_t o : occupied) r.empty_cells += o ? 0 : 1;
  // A square of k cells of side c covers max_gap_m only if k c >= max_gap_m; cells of the last
  // row or column are narrower, so those squares are measured in metres below.
  const std::size_t k = static_cast<std::size_t>(std::ceil(options.max_gap_m / c - 1e-9));
  if (r.empty_cells == 0 || k > nx || k > ny) return r;
  // s(i, j): the side (cells) of the largest all-empty square whose lowest corner cell is (i, j).
  std::vector<std::uint32_t> s(nx * ny, 0);
  for (std::size_t j = ny; j-- > 0;)
    for (std::size_t i = nx; i-- > 0;) {
      if (occupied[j * nx + i]) continue;
      const std::uint32_t right = i + 1 < nx ? s[j * nx + i + 1] : 0;
      const std::uint32_t up = j + 1 < ny ? s[(j + 1) * nx + i] : 0;
      const std::uint32_t diag = i + 1 < nx && j + 1 < ny ? s[(j + 1) * nx + i + 1] : 0;
      s[j * nx + i] = 1 + std::min({right, up, diag});
    }
  // Every k x k all-empty square marks its cells (a 2-D difference array, then prefix sums).
  std::vector<std::int32_t> d((nx + 1) * (ny + 1), 0);
  const auto at = [&](std::size_t i, std::size_t j) -> std::int32_t& { return d[j * (nx + 1) + i]; };
  bool any = false;
  for (std::size_t j = 0; j + k <= ny; ++j)
    for (std::size_t i = 0; i + k <= nx; ++i) {
      if (s[j * nx + i] < k) continue;
      // Its side in metres: the last cells of a row or column may be narrower than c.
      const double w = std::min(x1, x0 + double(i + k) * c) - (x0 + double(i) * c);
      const double h = std::min(y1, y0 + double(j + k) * c) - (y0 + double(j) * c);
      if (w < options.max_gap_m - 1e-9 || h < options.max_gap_m - 1e-9) continue;
      any = true;
      ++at(i, j);
      --at(i + k, j);
      --at(i, j + k);
      ++at(i + k, j + k);
    }
  if (!any) return r;
  std::vector<std::uint8_t> hole(nx * ny, 0);
  std::vector<std::int32_t> row(nx + 1, 0);
  for (std::size_t j = 0; j < ny; ++j) {
    std::int32_t run = 0;
    for (std::size_t i = 0; i < nx; ++i) {
      row[i] += at(i, j);
      run += row[i];
      hole[j * nx + i] = run > 0 ? 1 : 0;
    }
  }
  // Rectangles: each row's runs of hole cells not yet covered, a run extended to the next rows
  // while they hold it whole.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::uint8_t> used(nx * ny, 0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      if (!hole[j * nx + i] || used[j * nx + i]) continue;
      std::size_t e = i;
      while (e < nx && hole[j * nx + e] && !used[j * nx + e]) ++e;
      std::size_t f = j + 1;
      for (; f < ny; ++f) {
        bool same = true;
        for (std::size_t q = i; same && q < e; ++q) same = hole[f * nx + q] && !used[f * nx + q];
        if (!same) break;
      }
      for (std::size_t jj = j; jj < f; ++jj)
        for (std::size_t q = i; q < e; ++q) used[jj * nx + q] = 1;
      const Aabb box(Vec3(x0 + double(i) * c, y0 + double(j) * c, -inf),
                     Vec3(std::min(x1, x0 + double(e) * c), std::min(y1, y0 + double(f) * c), inf));
      const double area = (box.max_m.x() - box.min_m.x()) * (box.max_m.y() - box.min_m.y());
      r.hole_area_m2 += area;
      if (r.largest.empty() ||
          area > (r.largest.max_m.x() - r.largest.min_m.x()) * (r.largest.max_m.y() - r.largest.min_m.y()))
        r.largest = box;
      r.holes.push_back(box);
    }
  return r;
}

std::vector<PrismZone> holeZones(const CoverageReport& report) {
  std::vector<PrismZone> out;
  for (std::size_t n = 0; n < report.holes.size(); ++n) {
    const Aabb& b = report.holes[n];
    PrismZone z;
    z.inclusion = false;
    z.ring_m = {Eigen::Vector2d(b.min_m.x(), b.min_m.y()), Eigen::Vector2d(b.max_m.x(), b.min_m.y()),
                Eigen::Vector2d(b.max_m.x(), b.max_m.y()), Eigen::Vector2d(b.min_m.x(), b.max_m.y())};
    z.min_z_m = -std::numeric_limits<double>::infinity();
    z.max_z_m = std::numeric_limits<double>::infinity();
    z.name = "hole " + std::to_string(n);
    out.push_back(std::move(z));
  }
  return out;
}

}  // namespace torrt
