#include "support/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace torrt::test {

namespace {
double columnDist2(const Vec3f& q, MapKind kind, const Vec3& p) {
  const double dx = p.x() - q.x(), dy = p.y() - q.y();
  double dz = p.z() - q.z();
  if (kind == MapKind::Airborne && dz < 0) dz = 0;  // p is below q: q's column is beside p
  return dx * dx + dy * dy + dz * dz;
}
}  // namespace

double bruteClearance(const std::vector<Vec3f>& points, MapKind kind, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, columnDist2(q, kind, p));
  return std::sqrt(best);
}

namespace {
/// The points near a polyline's bounding box in a 2-D bucket grid (cells of at least cap_m in x
/// and y): a point more than cap_m from a query horizontally is more than cap_m away under either
/// rule, so only the 3 x 3 cells around the query's cell are scanned.
class NearPoints {
 public:
  NearPoints(const std::vector<Vec3f>& all_points, MapKind kind, const Path& path, double cap_m)
      : kind_(kind), cap_(cap_m) {
    Aabb box;
    for (const auto& p : path) box.extend(p);
    std::vector<Vec3f> points;
    for (const auto& q : all_points) {
      const bool near_xy = q.x() >= box.min_m.x() - cap_m && q.x() <= box.max_m.x() + cap_m &&
                           q.y() >= box.min_m.y() - cap_m && q.y() <= box.max_m.y() + cap_m;
      const bool near_z = q.z() <= box.max_m.z() + cap_m &&
                          (kind == MapKind::Airborne || q.z() >= box.min_m.z() - cap_m);  // columns reach down
      if (near_xy && near_z) points.push_back(q);
    }
    ox_ = box.min_m.x() - cap_m;
    oy_ = box.min_m.y() - cap_m;
    const double ex = box.max_m.x() - box.min_m.x() + 2 * cap_m, ey = box.max_m.y() - box.min_m.y() + 2 * cap_m;
    cell_ = std::max({cap_m, ex / 1024.0, ey / 1024.0, 1e-9});
    nx_ = std::max(1L, static_cast<long>(std::ceil(ex / cell_)));
    ny_ = std::max(1L, static_cast<long>(std::ceil(ey / cell_)));
    grid_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (const auto& q : points) {
      long ix, iy;
      cellOf(q.x(), q.y(), &ix, &iy);
      grid_[static_cast<std::size_t>(iy * nx_ + ix)].push_back(q);
    }
  }
  /// The exact clearance of p if below cap_m, else cap_m (still 1-Lipschitz).
  double clearance(const Vec3& p) const {
    long ix, iy;
    cellOf(p.x(), p.y(), &ix, &iy);
    double best = std::numeric_limits<double>::infinity();
    for (long y = std::max(0L, iy - 1); y <= std::min(ny_ - 1, iy + 1); ++y)
      for (long x = std::max(0L, ix - 1); x <= std::min(nx_ - 1, ix + 1); ++x)
        for (const auto& q : grid_[static_cast<std::size_t>(y * nx_ + x)])
          best = std::min(best, columnDist2(q, kind_, p));
    return std::min(cap_, std::sqrt(best));
  }

 private:
  void cellOf(double x, double y, long* ix, long* iy) const {
    *ix = std::clamp(static_cast<long>(std::floor((x - ox_) / cell_)), 0L, nx_ - 1);
    *iy = std::clamp(static_cast<long>(std::floor((y - oy_) / cell_)), 0L, ny_ - 1);
  }
  MapKind kind_;
  double cap_, ox_ = 0, oy_ = 0, cell_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<std::vector<Vec3f>> grid_;
};

/// Points along the polyline at most spacing_m apart, vertices included, in path order: each
/// neighbouring pair lies on one segment.
std::vector<Vec3> samplePolyline(const Path& path, double spacing_m) {
  std::vector<Vec3> samples;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m)));
    for (int k = 0; k < n; ++k) samples.push_back(path[i] + (path[i + 1] - path[i]) * (double(k) / n));
  }
  if (!path.empty()) samples.push_back(path.back());
  return samples;
}

unsigned oracleThreads() { return std::max(1u, std::min(4u, std::thread::hardware_concurrency())); }
}  // namespace

double bruteMinClearance(const std::vector<Vec3f>& all_points, MapKind kind, const Path& path, double spacing_m,
                         double cap_m) {
  const std::vector<Vec3> samples = samplePolyline(path, spacing_m);
  if (samples.empty()) return std::numeric_limits<double>::infinity();
  const NearPoints near(all_points, kind, path, cap_m);
  const unsigned nt = oracleThreads();
  std::vector<double> best(nt, std::numeric_limits<double>::infinity());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < nt; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < samples.size(); i += nt) best[t] = std::min(best[t], near.clearance(samples[i]));
    });
  }
  for (auto& th : threads) th.join();
  return std::min(cap_m, *std::min_element(best.begin(), best.end()));
}

ClearanceBracket bruteClearanceBracket(const std::vector<Vec3f>& all_points, MapKind kind, const Path& path,
                                       double floor_m, double tol_m, double cap_m) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3> samples = samplePolyline(path, 0.1);
  if (samples.empty()) return {inf, inf};
  const NearPoints near(all_points, kind, path, cap_m);
  std::vector<double> c(samples.size());
  const unsigned nt = oracleThreads();
  {
    std::vector<std::thread> threads;
    for (unsigned t = 0; t < nt; ++t)
      threads.emplace_back([&, t] {
        for (std::size_t i = t; i < samples.size(); i += nt) c[i] = near.clearance(samples[i]);
      });
    for (auto& th : threads) th.join();
  }
  const double upper0 = *std::min_element(c.begin(), c.end());
  // Each thread bisects its share of the intervals with its own running upper bound (never below
  // the final one, so a dropped interval's bound is still within tol of min(final upper, floor)).
  std::vector<double> lower(nt, upper0), upper(nt, upper0);
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < nt; ++t)
    threads.emplace_back([&, t] {
      struct Interval {
        Vec3 a, b;
        double ca, cb;
      };
      std::vector<Interval> stack;
      for (std::size_t i = t; i + 1 < samples.size(); i += nt) {
        stack.push_back({samples[i], samples[i + 1], c[i], c[i + 1]});
        while (!stack.empty()) {
          const Interval iv = stack.back();
          stack.pop_back();
          const double len = (iv.b - iv.a).norm();
          const double bound = std::max(0.0, 0.5 * (iv.ca + iv.cb - len));
          if (bound >= std::min(upper[t], floor_m) - tol_m || len < 1e-12) {
            lower[t] = std::min(lower[t], std::min(bound, std::min(iv.ca, iv.cb)));
            continue;
          }
          const Vec3 m = 0.5 * (iv.a + iv.b);
          const double cm = near.clearance(m);
          upper[t] = std::min(upper[t], cm);
          stack.push_back({iv.a, m, iv.ca, cm});
          stack.push_back({m, iv.b, cm, iv.cb});
        }
      }
    });
  for (auto& th : threads) th.join();
  return {*std::min_element(lower.begin(), lower.end()), *std::min_element(upper.begin(), upper.end())};
}

}  // namespace torrt::test

#include "support/data.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/scene_generator.hpp"

#include <map>
#include <mutex>

namespace torrt::test {
MapPtr campusMap() {
  static MapPtr m = PointCloudMap::fromPoints(generateCampus(), CleaningOptions{}, kDefaultMapName);
  return m;
}
const CheckerOptions& campusOptions() {
  static const CheckerOptions o = [] {
    const MapAnalysis an = analyzeMap(*campusMap(), AnalysisOptions{});
    CheckerOptions x;
    x.safe_distance_m = an.safe_distance_m;
    x.cspace = an.cspace;
    return x;
  }();
  return o;
}
CheckerPtr campusChecker() {
  static CheckerPtr cc = makeKdTreeChecker(campusMap(), campusOptions());
  return cc;
}

MapPtr realMap(const std::string& name) {
  static std::mutex mu;
  static std::map<std::string, MapPtr> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const std::string f = dataFile(name);
  MapPtr m = f.empty() ? nullptr : loadMap(f);
  cache[name] = m;
  return m;
}
}  // namespace torrt::test
