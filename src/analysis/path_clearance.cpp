// Exact polyline clearance (path_clearance.hpp). The points that can come within 16 m of the
// indexed region go into a horizontal grid (those within cap_m into a second one, made only if a
// query reaches past 16 m); each segment then visits only the cells within the best distance
// found so far of its own box, so after the first few segments the search is local. Distances
// are closed form:
//   point q (Full3d, or the top of a column): the projection of q onto the segment, clamped;
//   column below q (Airborne): the convex set {(q.x, q.y, z): z <= q.z}. Split the segment where
//   it crosses the height q.z: below it the distance is the horizontal distance to (q.x, q.y),
//   minimised by a 2D projection; above it, the distance to q itself.
#include "torrt/analysis/path_clearance.hpp"

#include "core/parallel.hpp"
#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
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
    if (d.z() > 0.0)
      hi = std::min(hi, tc);
    else
      lo = std::max(lo, tc);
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

/// The points of a box, sorted into a horizontal grid of cells: one pass over the map's runs
/// whose box meets it picks the points inside (two threads on large maps, each over its share of
/// those runs, in order), then a count and a fill pass over those alone (one float copy
/// of the points kept, 12 bytes each, and the cell starts). Within a cell the points keep the
/// map's order.
class Grid {
 public:
  Grid(const PointCloudMap& map, const Aabb& box, double cell) : cell_(cell), x0_(box.min_m.x()), y0_(box.min_m.y()) {
    nx_ = std::max<long>(1, static_cast<long>(std::ceil(box.size().x() / cell)) + 1);
    ny_ = std::max<long>(1, static_cast<long>(std::ceil(box.size().y() / cell)) + 1);
    const std::size_t cells = static_cast<std::size_t>(nx_ * ny_);
    const std::vector<Vec3f>& pts = map.points();
    const std::vector<Aabb>& runs = map.runBoxes();
    std::vector<std::size_t> meeting;  // the runs whose box meets the box, in order
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (!(runs[r].max_m.array() < box.min_m.array()).any() && !(runs[r].min_m.array() > box.max_m.array()).any())
        meeting.push_back(r);
    const unsigned threads = detail::passThreads(meeting.size() * PointCloudMap::kRunLength, 1000000);
    std::vector<std::vector<Vec3f>> inside(threads);
    std::vector<std::vector<std::uint32_t>> cell_of(threads);  // each inside point's cell, found on the same thread
    detail::runThreads(threads, [&](unsigned t) {
      const detail::Share s = detail::shareOf(meeting.size(), t, threads);
      for (std::size_t i = s.lo; i < s.hi; ++i) {
        const std::size_t r = meeting[i];
        const std::size_t end = std::min(pts.size(), (r + 1) * PointCloudMap::kRunLength);
        for (std::size_t k = r * PointCloudMap::kRunLength; k < end; ++k)
          if (box.contains(pts[k].cast<double>())) {
            inside[t].push_back(pts[k]);
            cell_of[t].push_back(static_cast<std::uint32_t>(index(pts[k].x(), pts[k].y())));
          }
      }
    });
    start_.assign(cells + 1, 0);
    for (const auto& part : cell_of)
      for (const std::uint32_t c : part) ++start_[c + 1];
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    kept_.resize(start_[cells]);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (unsigned t = 0; t < threads; ++t)
      for (std::size_t i = 0; i < inside[t].size(); ++i) kept_[fill[cell_of[t][i]]++] = inside[t][i];
  }

  /// Calls f(q) for every kept point whose cell meets [x0, x1] x [y0, y1].
  template <class F>
  void visit(double x0, double x1, double y0, double y1, F&& f) const {
    const long i0 = clampX(x0), i1 = clampX(x1), j0 = clampY(y0), j1 = clampY(y1);
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j * nx_ + i);
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) f(kept_[k].cast<double>());
      }
  }

 private:
  long clampX(double x) const { return std::clamp(static_cast<long>(std::floor((x - x0_) / cell_)), 0L, nx_ - 1); }
  long clampY(double y) const { return std::clamp(static_cast<long>(std::floor((y - y0_) / cell_)), 0L, ny_ - 1); }
  std::size_t index(double x, double y) const { return static_cast<std::size_t>(clampY(y) * nx_ + clampX(x)); }

  double cell_, x0_, y0_;
  long nx_ = 1, ny_ = 1;
  std::vector<Vec3f> kept_;
  std::vector<std::size_t> start_;
};

}  // namespace

namespace {
Aabb boxOf(const Path& path, const char* what) {
  if (path.empty()) throw InvalidArgument(std::string(what) + ": the path is empty");
  Aabb box(path.front(), path.front());
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite())
      throw InvalidArgument(std::string(what) + ": path point " + std::to_string(i) + " is not finite");
    box.min_m = box.min_m.cwiseMin(path[i]);
    box.max_m = box.max_m.cwiseMax(path[i]);
  }
  return box;
}
}  // namespace

struct ClearanceIndex::Impl {
  /// The near grid's margin [m]: clearances of a few metres (the usual) never need the far one.
  static constexpr double kNearM = 16.0;

  Impl(const PointCloudMap& map_in, MapKind kind, const Aabb& region_in, double cap)
      : map(map_in),
        airborne(kind == MapKind::Airborne),
        region(region_in),
        cap_m(cap),
        near_m(std::min(cap, kNearM)),
        near(build(map_in, region_in, near_m)) {
    // Where the near grid's box holds the whole map already (a region that covers it), the far
    // one would hold the same points: the near one serves every reach.
    const Aabb& b = map_in.bounds();
    near_holds_all = region.min_m.x() - near_m <= b.min_m.x() && region.min_m.y() - near_m <= b.min_m.y() &&
                     region.min_m.z() - near_m <= b.min_m.z() && region.max_m.x() + near_m >= b.max_m.x() &&
                     region.max_m.y() + near_m >= b.max_m.y();
  }

  static Grid build(const PointCloudMap& map, const Aabb& region, double margin_m) {
    // Every point that can be within margin_m of the region lies in it grown by margin_m; a column
    // reaches down from any height, so above the region nothing is cut on airborne maps (the
    // grid keeps the kind-independent superset: the query skips what does not apply).
    Aabb grown(region.min_m - Vec3::Constant(margin_m), region.max_m + Vec3::Constant(margin_m));
    grown.max_m.z() = std::numeric_limits<double>::infinity();
    // 2 m cells, coarser where the corridor is so large that they would pass ~4 million.
    const double area = (grown.max_m.x() - grown.min_m.x()) * (grown.max_m.y() - grown.min_m.y());
    return Grid(map, grown, std::max(2.0, std::sqrt(area / 4e6)));
  }

  /// A grid that holds every point within `reach` of the region: the near one, or the one out to
  /// cap_m, made on the first query that reaches past the near one (once, thread-safe).
  const Grid& gridFor(double reach) const {
    if (reach <= near_m || near_holds_all) return near;
    std::call_once(far_once, [this] { far = std::make_unique<Grid>(build(map, region, cap_m)); });
    return *far;
  }

  PathClearance query(const Path& path) const {
    const Aabb box = boxOf(path, "ClearanceIndex");
    const Vec3 tol = Vec3::Constant(1e-9 * (1.0 + region.size().maxCoeff()));
    if (!(box.min_m.array() >= (region.min_m - tol).array()).all() ||
        !(box.max_m.array() <= (region.max_m + tol).array()).all())
      throw InvalidArgument("ClearanceIndex: the path leaves the indexed region");
    // Searches with a growing reach: a pass that finds anything closer than its reach is exact
    // (every closer point lies within the reach of some segment's box); otherwise the reach
    // doubles, up to cap_m. The first pass is usually the last: clearances are a few metres.
    Closest best;
    std::size_t best_seg = 0;
    bool found = false;
    const std::size_t segments = path.size() == 1 ? 1 : path.size() - 1;
    for (double reach0 = std::min(cap_m, 4.0);; reach0 = std::min(cap_m, 2.0 * reach0)) {
      const Grid& grid = gridFor(reach0);
      best = Closest{};
      best.d2 = reach0 * reach0;
      for (std::size_t s = 0; s < segments; ++s) {
        const Vec3& a = path[s];
        const Vec3 d = path.size() == 1 ? Vec3::Zero() : Vec3(path[s + 1] - a);
        const double reach = std::sqrt(best.d2);
        const Vec3 lo = a.cwiseMin(a + d) - Vec3::Constant(reach), hi = a.cwiseMax(a + d) + Vec3::Constant(reach);
        const double before = best.d2;
        grid.visit(lo.x(), hi.x(), lo.y(), hi.y(), [&](const Vec3& q) {
          // Outside the segment's box grown by the reach, a point is farther than the best so far;
          // so is a column whose top is below it (a column reaches down through the heights).
          if (q.x() < lo.x() || q.x() > hi.x() || q.y() < lo.y() || q.y() > hi.y() || q.z() < lo.z()) return;
          if (airborne)
            columnCandidate(a, d, q, best);
          else if (q.z() <= hi.z())
            pointCandidate(a, d, q, 0.0, 1.0, best);
        });
        if (best.d2 < before) {
          best_seg = s;
          found = true;
        }
      }
      if (found || reach0 >= cap_m) break;
    }
    PathClearance r;
    r.capped = !found;
    r.clearance_m = found ? std::sqrt(best.d2) : cap_m;
    r.segment = best_seg;
    r.fraction = found ? best.t : 0.0;
    const Vec3 d = path.size() == 1 ? Vec3::Zero() : Vec3(path[best_seg + 1] - path[best_seg]);
    r.at = path[best_seg] + r.fraction * d;
    r.obstacle = best.obstacle;
    return r;
  }

  const PointCloudMap& map;
  bool airborne;
  Aabb region;
  double cap_m, near_m;
  Grid near;
  bool near_holds_all = false;
  mutable std::once_flag far_once;
  mutable std::unique_ptr<Grid> far;
};

ClearanceIndex::ClearanceIndex(const PointCloudMap& map, MapKind kind, const Aabb& region, double cap_m) {
  if (!std::isfinite(cap_m) || !(cap_m > 0.0))
    throw InvalidArgument("ClearanceIndex: cap_m " + std::to_string(cap_m) + " must be > 0");
  if (region.empty() || !region.min_m.allFinite() || !region.max_m.allFinite())
    throw InvalidArgument("ClearanceIndex: the region must be a finite, non-empty box");
  impl_ = std::make_unique<Impl>(map, kind, region, cap_m);
}
ClearanceIndex::~ClearanceIndex() = default;
ClearanceIndex::ClearanceIndex(ClearanceIndex&&) noexcept = default;
ClearanceIndex& ClearanceIndex::operator=(ClearanceIndex&&) noexcept = default;

PathClearance ClearanceIndex::path(const Path& path) const { return impl_->query(path); }

TrajectoryClearance ClearanceIndex::trajectory(const Trajectory& trajectory, double max_accel_mps2, double dt_s) const {
  if (trajectory.empty()) throw InvalidArgument("trajectoryClearance: the trajectory is empty");
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) throw InvalidArgument("trajectoryClearance: dt_s must be > 0");
  if (!std::isfinite(max_accel_mps2) || max_accel_mps2 < 0.0)
    throw InvalidArgument("trajectoryClearance: max_accel_mps2 must be >= 0");
  const std::vector<FlatState> samples = trajectory.sample(dt_s);
  Path chords;
  chords.reserve(samples.size());
  for (const FlatState& s : samples) chords.push_back(s.p_w_m);
  const PathClearance c = path(chords);
  TrajectoryClearance r;
  r.chord_bound_m = max_accel_mps2 * dt_s * dt_s / 8.0;
  r.clearance_m = std::max(0.0, c.clearance_m - r.chord_bound_m);
  const std::size_t i = std::min(c.segment, samples.size() - 1);
  const std::size_t j = std::min(i + 1, samples.size() - 1);
  r.t_s = samples[i].t_s + c.fraction * (samples[j].t_s - samples[i].t_s);
  r.at = c.at;
  return r;
}

PathClearance pathClearance(const PointCloudMap& map, MapKind kind, const Path& path, double cap_m) {
  return ClearanceIndex(map, kind, boxOf(path, "pathClearance"), cap_m).path(path);
}

TrajectoryClearance trajectoryClearance(const PointCloudMap& map, MapKind kind, const Trajectory& trajectory,
                                        double max_accel_mps2, double dt_s, double cap_m) {
  if (trajectory.empty()) throw InvalidArgument("trajectoryClearance: the trajectory is empty");
  Path samples;
  for (const FlatState& s : trajectory.sample(dt_s > 0.0 && std::isfinite(dt_s) ? dt_s : 1.0))
    samples.push_back(s.p_w_m);
  return ClearanceIndex(map, kind, boxOf(samples, "trajectoryClearance"), cap_m)
      .trajectory(trajectory, max_accel_mps2, dt_s);
}

}  // namespace torrt
