// Algorithm 4 (OUTOFRANGE, INTERP, CHECKPOINT), made certifiable: see docs/collision.md.
#include "torrt/collision/collision_checker.hpp"

#include "collision/height_field.hpp"
#include "collision/occupancy_voxels.hpp"
#include "torrt/core/error.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

namespace torrt {

std::string toString(PointStatus s) {
  switch (s) {
    case PointStatus::Free:
      return "free";
    case PointStatus::OutOfRange:
      return "out_of_range";
    case PointStatus::TooClose:
      return "too_close";
    case PointStatus::BelowSurface:
      return "below_surface";
    case PointStatus::Uncertified:
      return "uncertified";
  }
  return "unknown";
}

namespace {

/// OUTOFRANGE for a segment: the C-space is a box, hence convex: both ends inside => the whole
/// segment is. Returns the first end outside (or not finite), else null.
const Vec3* outOfRange(const Aabb& cspace, const Vec3& a, const Vec3& b) {
  for (const Vec3* p : {&a, &b})
    if (!p->allFinite() || !cspace.contains(*p)) return p;
  return nullptr;
}

}  // namespace

void CheckerOptions::validate() const {
  if (!std::isfinite(safe_distance_m) || !(safe_distance_m > 0.0))
    throw InvalidArgument("safe_distance_m: " + std::to_string(safe_distance_m) + " must be > 0");
  if (!std::isfinite(min_advance_ratio) || !(min_advance_ratio > 0.0) || min_advance_ratio > 1.0)
    throw InvalidArgument("min_advance_ratio: " + std::to_string(min_advance_ratio) + " must be in (0, 1]");
  if (!std::isfinite(height_cell_m) || height_cell_m < 0.0)
    throw InvalidArgument("height_cell_m: " + std::to_string(height_cell_m) + " must be >= 0");
  if (!cspace.empty() && !(cspace.min_m.allFinite() && cspace.max_m.allFinite()))
    throw InvalidArgument("cspace: bounds must be finite");
  for (std::size_t i = 0; i < zones.size(); ++i) zones[i].validate(i);
}

// What a checker and its inflated() views share.
struct CollisionChecker::Shared {
  std::shared_ptr<const DistanceBackend> backend;
  CheckerOptions options;  // options.safe_distance_m: the threshold of the fast rejections
  Aabb cspace;
  std::optional<HeightField> heights;     // airborne maps only
  std::optional<OccupancyVoxels> voxels;  // search backends only
  bool column_pyramid = false;            // airborne search backend: clearance from the pyramid alone
  mutable std::atomic<std::uint64_t> point_checks{0}, segment_checks{0}, clearance_queries{0};
};

CollisionChecker::CollisionChecker(std::shared_ptr<const DistanceBackend> backend, const CheckerOptions& options,
                                   MapPtr map) {
  if (!backend) throw InvalidArgument("backend: null");
  options.validate();
  if (!map && options.cspace.empty()) throw InvalidArgument("cspace: must be set for a checker without a map");
  if (!map && options.map_kind == MapKind::Airborne)
    throw InvalidArgument("map_kind: airborne needs a map (the columns under its points)");
  auto sh = std::make_shared<Shared>();
  sh->backend = std::move(backend);
  sh->options = options;
  sh->cspace = options.cspace.empty() ? map->bounds() : options.cspace;
  const bool search = map && sh->backend->cost() == BackendCost::Search;
  // The occupancy voxels and the surface raster are independent: on a large map the voxels are
  // built on a thread of their own meanwhile.
  std::thread voxel_thread;
  const auto build_voxels = [&] { sh->voxels.emplace(*map, options.map_kind, options.safe_distance_m); };
  if (search) {
    if (map->size() >= 1000000)
      voxel_thread = std::thread(build_voxels);
    else
      build_voxels();
  }
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{voxel_thread};
  if (map) sh->heights = HeightField::forChecker(*map, options);
  if (search) {
    // A search is costly: one-lookup rejections first, and on airborne maps the surface pyramid
    // (it bounds the distance to the columns, which hold the points, several times faster).
    if (sh->heights) sh->heights->prepareSurelyWithin(options.safe_distance_m);
    sh->column_pyramid = sh->heights.has_value();
  }
  if (voxel_thread.joinable()) voxel_thread.join();
  shared_ = std::move(sh);
  safe_m_ = options.safe_distance_m;
  min_advance_m_ = options.min_advance_ratio * options.safe_distance_m;
}

CollisionChecker::CollisionChecker(std::shared_ptr<Shared> shared, double safe_m, double min_advance_m)
    : shared_(std::move(shared)), safe_m_(safe_m), min_advance_m_(min_advance_m) {}

CollisionChecker CollisionChecker::inflated(double margin_m) const {
  const double s = safe_m_ + margin_m;
  if (!std::isfinite(s) || !(s > 0.0))
    throw InvalidArgument("margin_m: " + std::to_string(margin_m) + " leaves no positive safe distance");
  return CollisionChecker(shared_, s, shared_->options.min_advance_ratio * s);
}

const Aabb& CollisionChecker::cspace() const { return shared_->cspace; }
MapKind CollisionChecker::mapKind() const { return shared_->options.map_kind; }
const std::vector<PrismZone>& CollisionChecker::zones() const { return shared_->options.zones; }
const DistanceBackend& CollisionChecker::backend() const { return *shared_->backend; }
std::size_t CollisionChecker::memoryBytes() const { return shared_->backend->memoryBytes(); }

double CollisionChecker::clearance(const Vec3& p) const {
  const Shared& sh = *shared_;
  sh.clearance_queries.fetch_add(1, std::memory_order_relaxed);
  // Fast rejections: 0 is a valid lower bound for a point surely closer than S, and no search is made.
  if (surelyBlocked(p)) return 0.0;
  const double reject = sh.options.safe_distance_m;
  const double map_c = sh.column_pyramid
                           ? sh.heights->columnDistance(p, std::numeric_limits<double>::infinity(), reject)
                           : withColumns(sh.heights, p, sh.backend->distanceBound(p, reject));
  // The zones are obstacles too: the distance to a union is the smaller of the two.
  return sh.options.zones.empty() ? map_c : std::min(map_c, zoneClearance(sh.options.zones, p));
}

double CollisionChecker::clearanceExact(const Vec3& p) const {
  const Shared& sh = *shared_;
  sh.clearance_queries.fetch_add(1, std::memory_order_relaxed);
  const double map_c = withColumns(sh.heights, p, sh.backend->tightestBound(p));
  return sh.options.zones.empty() ? map_c : std::min(map_c, zoneClearance(sh.options.zones, p));
}

bool CollisionChecker::belowSurface(const Vec3& p) const { return shared_->heights && shared_->heights->below(p); }

bool CollisionChecker::surelyBlocked(const Vec3& p) const {
  const Shared& sh = *shared_;
  // The surface lookup first: a 2D grid, smaller and more often true than the voxels.
  return (sh.heights && sh.heights->surelyWithin(p)) || (sh.voxels && sh.voxels->occupied(p)) ||
         sh.backend->surelyBlocked(p, sh.options.safe_distance_m);
}

PointStatus CollisionChecker::blockedStatus(const Vec3& p, double c) const {
  if (c >= safe_m_) return PointStatus::Uncertified;
  return belowSurface(p) ? PointStatus::BelowSurface : PointStatus::TooClose;
}

PointCheck CollisionChecker::checkPoint(const Vec3& p) const {
  shared_->point_checks.fetch_add(1, std::memory_order_relaxed);
  PointCheck r;
  if (!p.allFinite() || !cspace().contains(p)) {
    r.status = PointStatus::OutOfRange;
    return r;
  }
  r.clearance_m = clearance(p);
  if (r.clearance_m < safe_m_) r.status = blockedStatus(p, r.clearance_m);
  return r;
}

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, const Vec3& b) const { return checkSegment(a, -1.0, b); }

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, double clearance_a, const Vec3& b) const {
  return checkSegment(a, clearance_a, b, -1.0);
}

SegmentCheck CollisionChecker::checkSegment(const Vec3& a, double clearance_a, const Vec3& b,
                                            double clearance_b) const {
  shared_->segment_checks.fetch_add(1, std::memory_order_relaxed);
  SegmentCheck r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  const double s = safe_m_;
  auto blocked = [&](const Vec3& p, double c) {
    r.free = false;
    r.blocked_at = p;
    r.reason = blockedStatus(p, c);
    return r;
  };
  if (const Vec3* out = outOfRange(cspace(), a, b)) {
    r.reason = PointStatus::OutOfRange;
    r.blocked_at = *out;
    return r;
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
    double lo, hi;      // along the segment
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

PrefixCheck CollisionChecker::certifiedPrefix(const Vec3& a, const Vec3& b) const {
  shared_->segment_checks.fetch_add(1, std::memory_order_relaxed);
  PrefixCheck r;
  r.last_valid = a;
  if (outOfRange(cspace(), a, b)) {
    r.reason = PointStatus::OutOfRange;
    return r;
  }
  const double len = (b - a).norm();
  // Each free query point certifies the ball of radius clearance - S, so [0, reach] is free;
  // the next query goes to its edge.
  double t = 0.0;
  while (true) {
    const Vec3 p = len > 0 ? Vec3(a + (b - a) * (t / len)) : a;
    ++r.queries;
    const double c = clearance(p);
    if (c < safe_m_) {
      r.reason = blockedStatus(p, c);
      break;
    }
    const double reach = t + (c - safe_m_);
    if (reach >= len) {
      r.free = true;
      r.fraction = 1.0;
      r.last_valid = b;
      return r;
    }
    r.fraction = reach / len;
    if (c - safe_m_ < min_advance_m_) {
      r.reason = PointStatus::Uncertified;
      break;
    }
    t = reach;
  }
  r.last_valid = a + (b - a) * r.fraction;
  return r;
}

QueryCounters CollisionChecker::counters() const {
  QueryCounters c;
  c.point_checks = shared_->point_checks.load(std::memory_order_relaxed);
  c.segment_checks = shared_->segment_checks.load(std::memory_order_relaxed);
  c.clearance_queries = shared_->clearance_queries.load(std::memory_order_relaxed);
  return c;
}

void CollisionChecker::resetCounters() const {
  shared_->point_checks = 0;
  shared_->segment_checks = 0;
  shared_->clearance_queries = 0;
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
    for (int k = 1; k < n; ++k)
      best = std::min(best, checker.clearance(path[i] + (path[i + 1] - path[i]) * (double(k) / n)));
  }
  return best;
}

}  // namespace torrt
