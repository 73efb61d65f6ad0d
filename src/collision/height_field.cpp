#include "collision/height_field.hpp"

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
  Level l0;
  l0.nx = nx_;
  l0.ny = ny_;
  l0.top.assign(static_cast<std::size_t>(nx_) * ny_, -std::numeric_limits<float>::infinity());
  for (const auto& p : points) {
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - x0_) / cell_)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - y0_) / cell_)), 0, ny_ - 1);
    float& t = l0.top[static_cast<std::size_t>(j) * nx_ + i];
    t = std::max(t, p.z());
  }
  levels_.push_back(std::move(l0));
  while (levels_.back().nx > 1 || levels_.back().ny > 1) {
    const Level& f = levels_.back();
    Level c;
    c.nx = (f.nx + 1) / 2;
    c.ny = (f.ny + 1) / 2;
    c.top.assign(static_cast<std::size_t>(c.nx) * c.ny, -std::numeric_limits<float>::infinity());
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        float& t = c.top[static_cast<std::size_t>(j / 2) * c.nx + i / 2];
        t = std::max(t, f.top[static_cast<std::size_t>(j) * f.nx + i]);
      }
    levels_.push_back(std::move(c));
  }
}

bool HeightField::below(const Vec3& p) const {
  // Within two cells horizontally of a point at or above p: cells finer than the scan's spacing
  // leave empty cells inside a sampled roof, and p is still under it.
  return horizontalDistanceAbove(p, 2.0 * cell_) < 2.0 * cell_;
}

double HeightField::horizontalDistanceAbove(const Vec3& p, double cap) const {
  double best = cap;
  search(static_cast<int>(levels_.size()) - 1, 0, 0, p.x(), p.y(), p.z(), best);
  return best;
}

void HeightField::search(int level, int i, int j, double px, double py, double pz, double& best) const {
  const Level& L = levels_[static_cast<std::size_t>(level)];
  if (L.top[static_cast<std::size_t>(j) * L.nx + i] < pz) return;
  const double span = cell_ * double(1 << level);
  const double xlo = x0_ + i * span, ylo = y0_ + j * span;
  const double dx = std::max({xlo - px, 0.0, px - (xlo + span)});
  const double dy = std::max({ylo - py, 0.0, py - (ylo + span)});
  const double d = std::sqrt(dx * dx + dy * dy);
  if (d >= best) return;
  if (level == 0) {
    best = d;
    return;
  }
  // Children nearest first, so that `best` shrinks early and prunes the rest.
  struct Child { int i, j; double d; };
  Child ch[4];
  int n = 0;
  const Level& C = levels_[static_cast<std::size_t>(level - 1)];
  const double cs = span * 0.5;
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      const int ci = 2 * i + di, cj = 2 * j + dj;
      if (ci >= C.nx || cj >= C.ny) continue;
      const double cx = x0_ + ci * cs, cy = y0_ + cj * cs;
      const double ex = std::max({cx - px, 0.0, px - (cx + cs)});
      const double ey = std::max({cy - py, 0.0, py - (cy + cs)});
      ch[n++] = {ci, cj, ex * ex + ey * ey};
    }
  for (int a = 1; a < n; ++a)  // insertion sort of at most 4
    for (int b = a; b > 0 && ch[b].d < ch[b - 1].d; --b) std::swap(ch[b], ch[b - 1]);
  for (int k = 0; k < n; ++k) search(level - 1, ch[k].i, ch[k].j, px, py, pz, best);
}

}  // namespace torrt
