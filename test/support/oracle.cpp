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

double bruteMinClearance(const std::vector<Vec3f>& all_points, MapKind kind, const Path& path, double spacing_m,
                         double cap_m) {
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
  std::vector<Vec3> samples;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m)));
    for (int k = 0; k < n; ++k) samples.push_back(path[i] + (path[i + 1] - path[i]) * (double(k) / n));
  }
  if (!path.empty()) samples.push_back(path.back());
  if (samples.empty()) return std::numeric_limits<double>::infinity();
  // A plain 2-D bucket grid (cells of at least cap_m in x and y): a point more than cap_m from a
  // sample horizontally is more than cap_m away under either rule, so only the 3 x 3 cells around
  // the sample's cell are scanned.
  const double ox = box.min_m.x() - cap_m, oy = box.min_m.y() - cap_m;
  const double ex = box.max_m.x() - box.min_m.x() + 2 * cap_m, ey = box.max_m.y() - box.min_m.y() + 2 * cap_m;
  const double cell = std::max({cap_m, ex / 1024.0, ey / 1024.0, 1e-9});
  const long nx = std::max(1L, static_cast<long>(std::ceil(ex / cell))), ny = std::max(1L, static_cast<long>(std::ceil(ey / cell)));
  std::vector<std::vector<Vec3f>> grid(static_cast<std::size_t>(nx * ny));
  const auto cellOf = [&](double x, double y, long* ix, long* iy) {
    *ix = std::clamp(static_cast<long>(std::floor((x - ox) / cell)), 0L, nx - 1);
    *iy = std::clamp(static_cast<long>(std::floor((y - oy) / cell)), 0L, ny - 1);
  };
  for (const auto& q : points) {
    long ix, iy;
    cellOf(q.x(), q.y(), &ix, &iy);
    grid[static_cast<std::size_t>(iy * nx + ix)].push_back(q);
  }
  const auto nearClearance = [&](const Vec3& p) {
    long ix, iy;
    cellOf(p.x(), p.y(), &ix, &iy);
    double best = std::numeric_limits<double>::infinity();
    for (long y = std::max(0L, iy - 1); y <= std::min(ny - 1, iy + 1); ++y)
      for (long x = std::max(0L, ix - 1); x <= std::min(nx - 1, ix + 1); ++x)
        for (const auto& q : grid[static_cast<std::size_t>(y * nx + x)]) best = std::min(best, columnDist2(q, kind, p));
    return std::sqrt(best);
  };
  const unsigned nt = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<double> best(nt, std::numeric_limits<double>::infinity());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < nt; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < samples.size(); i += nt) best[t] = std::min(best[t], nearClearance(samples[i]));
    });
  }
  for (auto& th : threads) th.join();
  return std::min(cap_m, *std::min_element(best.begin(), best.end()));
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
