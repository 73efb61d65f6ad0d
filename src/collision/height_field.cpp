#include "collision/height_field.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace torrt {

HeightField::HeightField(const std::vector<Vec3f>& points, const Aabb& bounds, double cell_m) {
  // Cap the grid at 2^24 cells by coarsening: a coarser grid is still a valid lower bound.
  cell_ = cell_m;
  const Vec3 size = bounds.size();
  while ((size.x() / cell_ + 1) * (size.y() / cell_ + 1) > double(1 << 24)) cell_ *= 1.5;
  x0_ = bounds.min_m.x();
  y0_ = bounds.min_m.y();
  nx_ = std::max(1, static_cast<int>(std::floor(size.x() / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor(size.y() / cell_)) + 1);
  // Levels are stored in 2 x 2 blocks, so the four children of a node are one 16-byte load, and
  // the leaves in 4 x 4 blocks, so the 16 leaves under a level-2 node are one 64-byte block. The
  // padding to whole blocks is empty: the searches need no range checks.
  auto make = [&](int nx, int ny, double span, int shift) {
    Level l;
    l.nx = nx;
    l.ny = ny;
    l.shift = shift;
    const int b = 1 << shift;
    l.bw = (nx + b - 1) / b;
    l.x0 = x0_;
    l.y0 = y0_;
    l.span = span;
    l.top.assign(
        static_cast<std::size_t>(l.bw) * static_cast<std::size_t>((ny + b - 1) / b) * static_cast<std::size_t>(b * b),
        -std::numeric_limits<float>::infinity());
    return l;
  };
  Level l0 = make(nx_, ny_, cell_, 2);
  // The map's points lie within its bounds, so the scaled offsets are >= 0 and their integer
  // part is the floor (std::floor is a library call on baseline x86-64).
  const auto cellOf = [](double q, int n) { return q >= 0.0 ? std::min(static_cast<int>(q), n - 1) : 0; };
  const auto raise = [&](std::vector<float>& top, std::size_t from, std::size_t to) {
    const double x0 = x0_, y0 = y0_, inv = 1.0 / cell_;
    const int nx = nx_, ny = ny_;
    for (std::size_t k = from; k < to; ++k) {
      const Vec3f& p = points[k];
      float& t = top[l0.index(cellOf((p.x() - x0) * inv, nx), cellOf((p.y() - y0) * inv, ny))];
      t = std::max(t, p.z());
    }
  };
  // On large maps each thread raises its own raster over its share of the points, and each
  // cell takes the largest.
  detail::maxOverShares(l0.top, -std::numeric_limits<float>::infinity(), points.size(),
                        detail::passThreads(points.size(), 2000000), raise);
  levels_.push_back(std::move(l0));
  while (levels_.back().nx > 1 || levels_.back().ny > 1) {
    const Level& f = levels_.back();
    Level c = make((f.nx + 1) / 2, (f.ny + 1) / 2, f.span * 2.0, 1);
    // Rows split between two threads on large levels (each node is written by one).
    const std::size_t nodes = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
    const unsigned threads = detail::passThreads(nodes, std::size_t{1} << 18);
    detail::runThreads(threads, [&](unsigned t) {
      const detail::Share rows = detail::shareOf(static_cast<std::size_t>(c.ny), t, threads);
      for (int j = static_cast<int>(rows.lo); j < static_cast<int>(rows.hi); ++j)
        for (int i = 0; i < c.nx; ++i)
          c.top[c.index(i, j)] = std::max(std::max(f.at(2 * i, 2 * j), f.at(2 * i + 1, 2 * j)),
                                          std::max(f.at(2 * i, 2 * j + 1), f.at(2 * i + 1, 2 * j + 1)));
    });
    levels_.push_back(std::move(c));
  }
  // 16 cells (2 S at the default cell of S / 8): most queries the planner makes are answered there.
  local_level_ = std::min(static_cast<int>(levels_.size()) - 1, 4);
}

namespace {
// out[i] = max(out[i], max(a[i], b[i]) + lift): the inner loop of the dilation for the two
// offsets (+-di) that share a lift, the same arithmetic in both versions, the wider one where
// the processor has AVX2. Rounding is monotonic, so max(x + lift, y + lift) = max(x, y) + lift
// exactly: the result is that of one pass per offset.
void liftedMax2Baseline(float* out, const float* a, const float* b, int n, float lift) {
  for (int i = 0; i < n; ++i) out[i] = std::max(out[i], std::max(a[i], b[i]) + lift);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void liftedMax2Avx2(float* out, const float* a, const float* b, int n, float lift) {
  for (int i = 0; i < n; ++i) out[i] = std::max(out[i], std::max(a[i], b[i]) + lift);
}
void liftedMax2(float* out, const float* a, const float* b, int n, float lift) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
    liftedMax2Avx2(out, a, b, n, lift);
  else
    liftedMax2Baseline(out, a, b, n, lift);
}
#else
void liftedMax2(float* out, const float* a, const float* b, int n, float lift) {
  liftedMax2Baseline(out, a, b, n, lift);
}
#endif
}  // namespace

void HeightField::prepareSurelyWithin(double s) {
  // Cell c's highest point exists somewhere in c, with its column below it. For p anywhere in
  // cell n, |horizontal offset| <= dmax(n, c), the largest distance between the two squares, so
  // p.z < top_c + sqrt(s^2 - dmax^2) puts that column closer than s. A grey-scale dilation, one
  // shifted row pass per group of offsets with the same lift; 1 cm of margin covers the float sums.
  const Level& L = levels_.front();  // the finest: 8 % fewer RRT iterations than level 1 on AHN3
  within_nx_ = L.nx;
  within_ny_ = L.ny;
  within_inv_span_ = 1.0 / L.span;
  const std::size_t nx = static_cast<std::size_t>(L.nx);
  within_.assign(nx * static_cast<std::size_t>(L.ny), -std::numeric_limits<float>::infinity());
  const int r = static_cast<int>(std::ceil(s / L.span));
  // The cell tops row by row with r cells of -inf around (no column there: an offset that reads
  // one changes nothing), so that no offset needs a range check.
  const std::size_t w = nx + 2 * static_cast<std::size_t>(r);
  std::vector<float> rows(w * (static_cast<std::size_t>(L.ny) + 2 * static_cast<std::size_t>(r)),
                          -std::numeric_limits<float>::infinity());
  const unsigned threads = detail::passThreads(within_.size(), std::size_t{1} << 20);
  detail::runThreads(threads, [&](unsigned t) {
    const detail::Share share = detail::shareOf(static_cast<std::size_t>(L.ny), t, threads);
    for (int j = static_cast<int>(share.lo); j < static_cast<int>(share.hi); ++j)
      for (int i = 0; i < L.nx; ++i)
        rows[static_cast<std::size_t>(j + r) * w + static_cast<std::size_t>(i + r)] = L.at(i, j);
  });
  // The kernel by |dj| >= 0, then |di| >= 0: the offsets (+-di, +-dj) share a lift.
  struct Offset {
    int di;
    float lift;
  };
  std::vector<std::vector<Offset>> kernel(static_cast<std::size_t>(r) + 1);
  for (int dj = 0; dj <= r; ++dj)
    for (int di = 0; di <= r; ++di) {
      const double dmax = L.span * std::hypot(di + 1.0, dj + 1.0);
      if (dmax < s)
        kernel[static_cast<std::size_t>(dj)].push_back({di, static_cast<float>(std::sqrt(s * s - dmax * dmax) - 0.01)});
    }
  // Rows split between two threads on large rasters: each output row is written by one only.
  // Per output row and dj, the larger of the rows dj above and dj below, once; then each di of
  // that dj reads it at +-di. The output row stays in L1, the 2 r + 1 input rows around it in L2.
  const auto band = [&](int row_lo, int row_hi) {
    std::vector<float> pair(w);
    for (int j = row_lo; j < row_hi; ++j) {
      float* out = within_.data() + static_cast<std::size_t>(j) * nx;
      const float* centre = rows.data() + static_cast<std::size_t>(j + r) * w;
      for (int dj = 0; dj <= r; ++dj) {
        const std::vector<Offset>& row_kernel = kernel[static_cast<std::size_t>(dj)];
        if (row_kernel.empty()) continue;
        const float* up = centre + static_cast<std::ptrdiff_t>(dj) * static_cast<std::ptrdiff_t>(w);
        const float* down = centre - static_cast<std::ptrdiff_t>(dj) * static_cast<std::ptrdiff_t>(w);
        for (std::size_t i = 0; i < w; ++i) pair[i] = std::max(up[i], down[i]);
        const float* mid = pair.data() + r;
        for (const Offset& k : row_kernel) liftedMax2(out, mid + k.di, mid - k.di, L.nx, k.lift);
      }
    }
  };
  detail::runThreads(threads, [&](unsigned t) {
    const detail::Share rows_of = detail::shareOf(static_cast<std::size_t>(L.ny), t, threads);
    band(static_cast<int>(rows_of.lo), static_cast<int>(rows_of.hi));
  });
}

std::optional<HeightField> HeightField::forChecker(const PointCloudMap& map, const CheckerOptions& opt) {
  if (opt.map_kind != MapKind::Airborne) return std::nullopt;
  const double cell = opt.height_cell_m > 0 ? opt.height_cell_m : std::max(0.05, opt.safe_distance_m / 8.0);
  return HeightField(map.points(), map.bounds(), cell);
}

bool HeightField::below(const Vec3& p) const {
  // Within two cells horizontally of a point at or above p: cells finer than the scan's spacing
  // leave empty cells inside a sampled roof, and p is still under it. A cell three or more
  // indices away is at least two cells away, so the 5 x 5 neighbourhood decides.
  const double fx = (p.x() - x0_) / cell_, fy = (p.y() - y0_) / cell_;
  if (!(fx > -3.0 && fy > -3.0 && fx < nx_ + 3.0 && fy < ny_ + 3.0)) return false;
  const int ci = static_cast<int>(std::floor(fx)), cj = static_cast<int>(std::floor(fy));
  const double r2 = 4.0 * cell_ * cell_;
  const Level& L = levels_.front();
  for (int j = std::max(0, cj - 2); j <= std::min(ny_ - 1, cj + 2); ++j)
    for (int i = std::max(0, ci - 2); i <= std::min(nx_ - 1, ci + 2); ++i) {
      if (L.at(i, j) >= p.z() && L.gap2(i, j, p.x(), p.y()) < r2) return true;
    }
  return false;
}

double HeightField::horizontalDistanceAbove(const Vec3& p, double cap) const {
  double best = cap;
  search(static_cast<int>(levels_.size()) - 1, 0, 0, p.x(), p.y(), p.z(), best);
  return best;
}

void HeightField::search(int level, int i, int j, double px, double py, double pz, double& best) const {
  const Level& L = levels_[static_cast<std::size_t>(level)];
  if (L.at(i, j) < pz) return;
  const double d = std::sqrt(L.gap2(i, j, px, py));
  if (d >= best) return;
  if (level == 0) {
    best = d;
    return;
  }
  // Children nearest first, so that `best` shrinks early and prunes the rest.
  struct Child {
    int i, j;
    double d;
  };
  Child ch[4];
  int n = 0;
  const Level& C = levels_[static_cast<std::size_t>(level - 1)];
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      const int ci = 2 * i + di, cj = 2 * j + dj;
      if (ci < C.nx && cj < C.ny) ch[n++] = {ci, cj, C.gap2(ci, cj, px, py)};
    }
  for (int a = 1; a < n; ++a)  // insertion sort of at most 4
    for (int b = a; b > 0 && ch[b].d < ch[b - 1].d; --b) std::swap(ch[b], ch[b - 1]);
  for (int k = 0; k < n; ++k) search(level - 1, ch[k].i, ch[k].j, px, py, pz, best);
}

double HeightField::columnDistance(const Vec3& p, double cap, double reject_below) const {
  double best2 = cap * cap;
  const double reject2 = reject_below * reject_below;
  // Local first: the 3 x 3 nodes around p on level local_level_ (16 cells wide each); every
  // other node is at least one such span away horizontally, so if the answer is within a span it
  // is final. Otherwise (high above everything) the whole pyramid.
  const int lv = local_level_;
  if (lv > 0) {
    const double span = cell_ * double(1 << lv);
    const double fx = (p.x() - x0_) / span, fy = (p.y() - y0_) / span;
    const Level& L = levels_[static_cast<std::size_t>(lv)];
    if (fx >= 0 && fy >= 0 && fx < L.nx && fy < L.ny) {
      const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
      struct Node {
        int i, j;
        double d2;
      };
      Node nb[9];
      int n = 0;
      for (int j = std::max(0, j0 - 1); j <= std::min(L.ny - 1, j0 + 1); ++j)
        for (int i = std::max(0, i0 - 1); i <= std::min(L.nx - 1, i0 + 1); ++i) {
          const double d2 = bound2(L, i, j, p);
          if (d2 < best2) nb[n++] = {i, j, d2};
        }
      for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && nb[b].d2 < nb[b - 1].d2; --b) std::swap(nb[b], nb[b - 1]);
      for (int k = 0; k < n; ++k) {
        if (nb[k].d2 >= best2) break;
        if (searchColumns(lv, nb[k].i, nb[k].j, p, reject2, best2)) return 0.0;
      }
      if (best2 <= span * span) return std::sqrt(best2);
    }
  }
  const int root = static_cast<int>(levels_.size()) - 1;
  const double d2 = bound2(levels_.back(), 0, 0, p);
  if (d2 < best2) {
    if (root == 0) return d2 < reject2 ? 0.0 : std::sqrt(d2);  // a single cell
    if (searchColumns(root, 0, 0, p, reject2, best2)) return 0.0;
  }
  return std::sqrt(best2);
}

bool HeightField::searchColumns(int level, int i, int j, const Vec3& p, double reject2, double& best2) const {
  // The node's own bound is < best2 (checked by the caller). Level 2 skips level 1: its 16 leaves
  // are one 4 x 4 block of level 0, and only the nearest one matters. (Skipping level 3 the same
  // way from level 4 measured no faster.)
  if (level == 2) return takeLeaf(leafBlockBound2(i, j, p), reject2, best2);
  const Level& C = levels_[static_cast<std::size_t>(level - 1)];
  double dx[2], dy[2];
  gaps2(C.x0, C.span, 2 * i, 2, p.x(), dx);
  gaps2(C.y0, C.span, 2 * j, 2, p.y(), dy);
  // The children (2i + (k & 1), 2j + (k >> 1)): empty ones have an infinite bound.
  double d2[4];
  if (level == 1) {  // leaves, in level 0's 4 x 4 blocks (a level-1 root or local level): the nearest one
    for (int k = 0; k < 4; ++k) d2[k] = withTop(dx[k & 1] + dy[k >> 1], C.at(2 * i + (k & 1), 2 * j + (k >> 1)), p.z());
    return takeLeaf(std::min(std::min(d2[0], d2[1]), std::min(d2[2], d2[3])), reject2, best2);
  }
  const float* top = C.block(i, j);  // one 2 x 2 block
  for (int k = 0; k < 4; ++k) d2[k] = withTop(dx[k & 1] + dy[k >> 1], top[k], p.z());
  int order[4];
  int n = 0;
  for (int k = 0; k < 4; ++k)
    if (d2[k] < best2) order[n++] = k;
  for (int a = 1; a < n; ++a)
    for (int b = a; b > 0 && d2[order[b]] < d2[order[b - 1]]; --b) std::swap(order[b], order[b - 1]);
  for (int k = 0; k < n; ++k) {
    const int c = order[k];
    if (d2[c] >= best2) break;  // sorted: the rest are no closer
    if (searchColumns(level - 1, 2 * i + (c & 1), 2 * j + (c >> 1), p, reject2, best2)) return true;
  }
  return false;
}

double HeightField::leafBlockBound2(int i, int j, const Vec3& p) const {
  // Branch-free over the 16 leaves: cheaper than ordering and pruning four nodes of four, and the
  // same answer, since a node's bound never exceeds its children's.
  const Level& L = levels_.front();
  const float* top = L.block(i, j);
  double dx[4], dy[4];
  gaps2(L.x0, L.span, 4 * i, 4, p.x(), dx);
  gaps2(L.y0, L.span, 4 * j, 4, p.y(), dy);
  double d2[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d2[4 * r + c] = withTop(dx[c] + dy[r], top[4 * r + c], p.z());
  double m = d2[0];
  for (int k = 1; k < 16; ++k) m = std::min(m, d2[k]);
  return m;
}

}  // namespace torrt
