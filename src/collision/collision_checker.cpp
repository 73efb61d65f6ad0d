// Algorithm 4 (OUTOFRANGE, INTERP, CHECKPOINT), made certifiable: see docs/collision.md.
#include "torrt/collision/collision_checker.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace torrt {

std::string toString(PointStatus s) {
  switch (s) {
    case PointStatus::Free: return "free";
    case PointStatus::OutOfRange: return "out_of_range";
    case PointStatus::TooClose: return "too_close";
    case PointStatus::BelowSurface: return "below_surface";
    case PointStatus::Uncertified: return "uncertified";
  }
  return "unknown";
}

void CheckerOptions::validate() const {
  if (!std::isfinite(safe_distance_m) || !(safe_distance_m > 0.0))
    throw InvalidArgument("safe_distance_m: " + std::to_string(safe_distance_m) + " must be > 0");
  if (!std::isfinite(min_advance_ratio) || !(min_advance_ratio > 0.0) || min_advance_ratio > 1.0)
    throw InvalidArgument("min_advance_ratio: " + std::to_string(min_advance_ratio) + " must be in (0, 1]");
  if (!std::isfinite(height_cell_m) || height_cell_m < 0.0)
    throw InvalidArgument("height_cell_m: " + std::to_string(height_cell_m) + " must be >= 0");
  if (!cspace.empty() && !(cspace.min_m.allFinite() && cspace.max_m.allFinite()))
    throw InvalidArgument("cspace: bounds must be finite");
}

PointCheck CollisionChecker::checkPoint(const Vec3& p) const {
  point_checks_.fetch_add(1, std::memory_order_relaxed);
  PointCheck r;
  if (!p.allFinite() || !cspace().contains(p)) {
    r.status = PointStatus::OutOfRange;
    return r;
  }
  r.clearance_m = clearance(p);
  if (r.clearance_m < safeDistance()) r.status = belowSurface(p) ? PointStatus::BelowSurface : PointStatus::TooClose;
  return r;
}

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, const Vec3& b) const {
  return checkSegment(a, -1.0, b);
}

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, double clearance_a, const Vec3& b) const {
  segment_checks_.fetch_add(1, std::memory_order_relaxed);
  SegmentCheck r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  const double s = safeDistance();
  auto blocked = [&](const Vec3& p, double c) {
    r.free = false;
    r.blocked_at = p;
    r.reason = c < s ? (belowSurface(p) ? PointStatus::BelowSurface : PointStatus::TooClose) : PointStatus::Uncertified;
    return r;
  };
  // OUTOFRANGE: the C-space is a box, hence convex: both ends inside => the whole segment is.
  for (const Vec3* p : {&a, &b}) {
    if (!p->allFinite() || !cspace().contains(*p)) {
      r.reason = PointStatus::OutOfRange;
      r.blocked_at = *p;
      return r;
    }
  }
  auto query = [&](const Vec3& p) {
    ++r.queries;
    const double c = clearance(p);
    r.min_clearance_m = std::min(r.min_clearance_m, c);
    return c;
  };
  // Cheap rejection first: the far end is where a new edge most often hits.
  const double cb = query(b);
  r.end_clearance_m = cb;
  if (cb < s) return blocked(b, cb);
  double ca = clearance_a;
  if (ca < 0.0) {
    ca = query(a);
    if (ca < s) return blocked(a, ca);
  } else {
    r.min_clearance_m = std::min(r.min_clearance_m, ca);
  }
  const Vec3 d = b - a;
  const double len = d.norm();
  if (len == 0.0) {
    r.free = true;
    return r;
  }
  const Vec3 u = d / len;
  // A free point with clearance c certifies the ball of radius c - S around it (the distance to
  // the obstacle set is 1-Lipschitz). March from both ends until the certified intervals meet.
  // Where a side's margin c - S shrinks, the march would crawl toward the point where the bound
  // reaches S and only give up at the minimum advance (Uncertified, ~8 queries later); instead
  // the side extrapolates the shrinking margin linearly and probes once just past the predicted
  // crossing: a probe closer than S ends the check there (that point is not certified either),
  // a free probe is ignored. Probes only ever turn a check blocked earlier, so `free` still
  // certifies the whole segment.
  double t[2] = {0.0, len};  // query positions, from a (side 0) and from b (side 1)
  double c[2] = {ca, cb};
  bool probed[2] = {false, false};
  auto margin = [&](int k) { return c[k] - s; };
  int k = 0;
  while (t[0] + margin(0) < t[1] - margin(1)) {
    const double sign = k == 0 ? 1.0 : -1.0;
    const double adv = margin(k);
    if (adv < min_advance_m_) return blocked(a + u * t[k], c[k]);
    t[k] += sign * adv;
    c[k] = query(a + u * t[k]);
    if (c[k] < s) return blocked(a + u * t[k], c[k]);
    const double e = margin(k);
    if (!probed[k] && e < 0.9 * adv) {
      // The margin fell by adv - e over a distance adv: it reaches 0 about e * adv / (adv - e)
      // further on; probe e beyond that, if still inside the uncertified gap.
      const double tp = t[k] + sign * (e * adv / (adv - e) + e);
      if ((tp - (t[0] + margin(0))) * (t[1] - margin(1) - tp) > 0.0) {
        probed[k] = true;
        const Vec3 pp = a + u * tp;
        const double cp = query(pp);
        if (cp < s) return blocked(pp, cp);
      }
    }
    k = 1 - k;
  }
  r.free = true;
  return r;
}

QueryCounters CollisionChecker::counters() const {
  QueryCounters c;
  c.point_checks = point_checks_.load(std::memory_order_relaxed);
  c.segment_checks = segment_checks_.load(std::memory_order_relaxed);
  c.clearance_queries = clearance_queries_.load(std::memory_order_relaxed);
  return c;
}

void CollisionChecker::resetCounters() const {
  point_checks_ = 0;
  segment_checks_ = 0;
  clearance_queries_ = 0;
}

double pathMinClearance(const CollisionChecker& checker, const Path& path, double spacing_m) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    best = std::min(best, checker.clearance(path[i]));
    if (i + 1 == path.size()) break;
    const double len = (path[i + 1] - path[i]).norm();
    const int n = static_cast<int>(std::ceil(len / spacing_m));
    for (int k = 1; k < n; ++k) best = std::min(best, checker.clearance(path[i] + (path[i + 1] - path[i]) * (double(k) / n)));
  }
  return best;
}

}  // namespace torrt
