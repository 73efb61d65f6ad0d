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
  const unsigned nt = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<double> best(nt, std::numeric_limits<double>::infinity());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < nt; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < samples.size(); i += nt)
        best[t] = std::min(best[t], bruteClearance(points, kind, samples[i]));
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
