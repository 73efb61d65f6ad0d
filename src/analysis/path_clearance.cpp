// Exact polyline clearance (path_clearance.hpp). The points that can come within cap_m of the
// polyline's bounding box go into a horizontal grid; each segment then visits only the cells
// within the best distance found so far of its own box, so after the first few segments the
// search is local. Distances are closed form:
//   point q (Full3d, or the top of a column): the projection of q onto the segment, clamped;
//   column below q (Airborne): the convex set {(q.x, q.y, z): z <= q.z}. Split the segment where
//   it crosses the height q.z: below it the distance is the horizontal distance to (q.x, q.y),
//   minimised by a 2D projection; above it, the distance to q itself.
#include "torrt/analysis/path_clearance.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace torrt {
namespace {

struct Closest {
  double d2 = std::numeric_limits<double>::infinity();
  double t = 0.0;
  Vec3 obstacle{Vec3::Zero()};
};

/// Parameter in [lo, hi] of the point of a + t d nearest to q, using only the axes in `mask`.
double project(const Vec3& a, const Vec3& d, const Vec3& q, const Vec3& mask, double lo, double hi) {
  const Vec3 dm = d.cwiseProduct(mask);
  const double dd = dm.squaredNorm();
  const double t = dd > 0.0 ? (q - a).cwiseProduct(mask).dot(dm) / dd : lo;
  return std::clamp(t, lo, hi);
}

void pointCandidate(const Vec3& a, const Vec3& d, const Vec3& q, double lo, double hi, Closest& best) {
  const double t = project(a, d, q, Vec3::Ones(), lo, hi);
  const double d2 = (a + t * d - q).squaredNorm();
  if (d2 < best.d2) best = {d2, t, q};
}

void columnCandidate(const Vec3& a, const Vec3& d, const Vec3& q, Closest& best) {
  // The part of the segment at or below q.z: [lo, hi] in t.
  double lo = 0.0, hi = 1.0;
  if (d.z() != 0.0) {
    const double tc = (q.z() - a.z()) / d.z();
    if (d.z() > 0.0) hi = std::min(hi, tc); else lo = std::max(lo, tc);
  } else if (a.z() > q.z()) {
    lo = 1.0, hi = 0.0;  // wholly above the top
  }
  if (lo <= hi) {
    const Vec3 xy(1.0, 1.0, 0.0);
    const double t = project(a, d, q, xy, lo, hi);
    const Vec3 p = a + t * d;
    const double d2 = (p - q).cwiseProduct(xy).squaredNorm();
    if (d2 < best.d2) best = {d2, t, Vec3(q.x(), q.y(), std::min(p.z(), q.z()))};
  }
  // Above the top the nearest column point is q itself.
  if (lo > 0.0) pointCandidate(a, d, q, 0.0, std::min(1.0, lo), best);
  if (hi < 1.0) pointCandidate(a, d, q, std::max(0.0, hi), 1.0, best);
}

class Grid {
 public:
  Grid(const std::vector<Vec3f>& pts, const Aabb& box, double cell) : cell_(cell), x0_(box.min_m.x()), y0_(box.min_m.y()) {
    nx_ = std::max<long>(1, static_cast<long>(std::ceil(box.size().x() / cell)) + 1);
    ny_ = std::max<long>(1, static_cast<long>(std::ceil(box.size().y() / cell)) + 1);
    std::vector<std::size_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    std::vector<std::size_t> cell_of;
    for (const Vec3f& p : pts) {
      if (!box.contains(p.cast<double>())) continue;
      cell_of.push_back(index(p.x(), p.y()));
      kept_.push_back(p.cast<double>());
      ++count[cell_of.back() + 1];
    }
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    start_ = count;
    order_.resize(kept_.size());
    for (std::size_t i = 0; i < kept_.size(); ++i) order_[count[cell_of[i]]++] = i;
  }

  /// Calls f(q) for every kept point whose cell meets [x0, x1] x [y0, y1].
  template <class F>
  void visit(double x0, double x1, double y0, double y1, F&& f) const {
    const long i0 = clampX(x0), i1 = clampX(x1), j0 = clampY(y0), j1 = clampY(y1);
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j * nx_ + i);
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) f(kept_[order_[k]]);
      }
  }

 private:
  long clampX(double x) const { return std::clamp(static_cast<long>(std::floor((x - x0_) / cell_)), 0L, nx_ - 1); }
  long clampY(double y) const { return std::clamp(static_cast<long>(std::floor((y - y0_) / cell_)), 0L, ny_ - 1); }
  std::size_t index(double x, double y) const { return static_cast<std::size_t>(clampY(y) * nx_ + clampX(x)); }

  double cell_, x0_, y0_;
  long nx_ = 1, ny_ = 1;
  std::vector<Vec3> kept_;
  std::vector<std::size_t> start_, order_;
};

}  // namespace

PathClearance pathClearance(const PointCloudMap& map, MapKind kind, const Path& path, double cap_m) {
  if (path.empty()) throw InvalidArgument("pathClearance: the path is empty");
  if (!std::isfinite(cap_m) || !(cap_m > 0.0))
    throw InvalidArgument("pathClearance: cap_m " + std::to_string(cap_m) + " must be > 0");
  Aabb box(path.front(), path.front());
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) throw InvalidArgument("pathClearance: path point " + std::to_string(i) + " is not finite");
    box.min_m = box.min_m.cwiseMin(path[i]);
    box.max_m = box.max_m.cwiseMax(path[i]);
  }
  const bool airborne = kind == MapKind::Airborne;
  // Every point that can be within cap_m of the polyline lies in its box grown by cap_m; on an
  // airborne map a column reaches down from any height, so only the lower bound of z is kept.
  Aabb near(box.min_m - Vec3::Constant(cap_m), box.max_m + Vec3::Constant(cap_m));
  if (airborne) near.max_m.z() = std::numeric_limits<double>::infinity();
  const Grid grid(map.points(), near, std::max(1.0, cap_m / 16.0));

  PathClearance r;
  Closest best;
  best.d2 = cap_m * cap_m;
  std::size_t best_seg = 0;
  bool found = false;
  const std::size_t segments = path.size() == 1 ? 1 : path.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const Vec3& a = path[s];
    const Vec3 d = path.size() == 1 ? Vec3::Zero() : Vec3(path[s + 1] - a);
    const double reach = std::sqrt(best.d2);
    const Vec3 lo = a.cwiseMin(a + d) - Vec3::Constant(reach), hi = a.cwiseMax(a + d) + Vec3::Constant(reach);
    const double before = best.d2;
    grid.visit(lo.x(), hi.x(), lo.y(), hi.y(), [&](const Vec3& q) {
      // A point (or a column's top) below the reach is farther than the best so far; so is a
      // point above it, but a column reaches down through the segment's heights.
      if (q.z() < lo.z() || (!airborne && q.z() > hi.z())) return;
      if (airborne) columnCandidate(a, d, q, best);
      else pointCandidate(a, d, q, 0.0, 1.0, best);
    });
    if (best.d2 < before) {
      best_seg = s;
      found = true;
    }
  }
  r.capped = !found;
  r.clearance_m = found ? std::sqrt(best.d2) : cap_m;
  r.segment = best_seg;
  r.fraction = found ? best.t : 0.0;
  const Vec3 d = path.size() == 1 ? Vec3::Zero() : Vec3(path[best_seg + 1] - path[best_seg]);
  r.at = path[best_seg] + r.fraction * d;
  r.obstacle = best.obstacle;
  return r;
}

}  // namespace torrt
