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
  return checkSegment(a, clearance_a, b, -1.0);
}

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, double clearance_a, const Vec3& b, double clearance_b) const {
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
  double cb = clearance_b;
  if (cb < 0.0) {
    cb = query(b);
  } else {
    r.min_clearance_m = std::min(r.min_clearance_m, cb);
  }
  r.end_clearance_m = cb;
  if (cb < s) return blocked(b, cb);
  double ca = clearance_a;
  if (ca < 0.0) {
    ca = query(a);
    if (ca < s) return blocked(a, ca);
  } else {
    r.min_clearance_m = std::min(r.min_clearance_m, ca);
  }
  // From here on the segment is walked from its lexicographically smaller end, so that [a, b]
  // and [b, a] make the very same queries: a path re-checked edge by edge, in either direction
  // and without the stored clearances (which are the same clearance() values), gets the same
  // answer as the planner did.
  const bool flip = std::lexicographical_compare(b.data(), b.data() + 3, a.data(), a.data() + 3);
  const Vec3& lo = flip ? b : a;
  const Vec3& hi = flip ? a : b;
  const double c_lo = flip ? cb : ca, c_hi = flip ? ca : cb;
  const Vec3 d = hi - lo;
  const double len = d.norm();
  if (len == 0.0) {
    r.free = true;
    return r;
  }
  const Vec3 u = d / len;
  // A free point with clearance c certifies the ball of radius c - S around it (the distance to
  // the obstacle set is 1-Lipschitz). The two ends certify a prefix and a suffix; each query then
  // goes to the middle of an uncertified gap: its ball either covers the gap or leaves two
  // shorter ones. A query closer than S ends the check there, as does a ball thinner than the
  // minimum advance (Uncertified). The middle, not the gap's edge, because a ball there covers
  // its whole diameter, and because a stretch that dips below S is hit after a few halvings
  // instead of approached by ever shorter steps.
  // Of the two halves a query leaves, the one beside the smaller clearance goes first: that is
  // where a blocked segment is found soonest (a free one makes the same queries in any order).
  struct Gap {
    double lo, hi;    // along the segment
    double c_lo, c_hi;  // clearance at the centres of the balls that bound it
  };
  Gap stack[64];
  int n = 0;
  if (c_lo - s + (c_hi - s) < len) stack[n++] = {c_lo - s, len - (c_hi - s), c_lo, c_hi};
  while (n > 0) {
    const Gap g = stack[--n];
    const double mid = 0.5 * (g.lo + g.hi);
    const Vec3 pm = lo + u * mid;
    const double c = query(pm);
    if (c < s) return blocked(pm, c);
    const double rad = c - s;
    if (rad >= 0.5 * (g.hi - g.lo)) continue;
    if (rad < min_advance_m_ || n + 2 > 64) return blocked(pm, c);
    const Gap left{g.lo, mid - rad, g.c_lo, c}, right{mid + rad, g.hi, c, g.c_hi};
    if (g.c_lo <= g.c_hi) {
      stack[n++] = right;
      stack[n++] = left;
    } else {
      stack[n++] = left;
      stack[n++] = right;
    }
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

long firstUncertifiedEdge(const CollisionChecker& checker, const Path& path) {
  if (path.empty()) return 0;
  if (path.size() == 1) return checker.checkPoint(path[0]).free() ? -1 : 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!checker.checkSegment(path[i], path[i + 1]).free) return static_cast<long>(i);
  return -1;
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
