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

double bruteMinClearance(const std::vector<Vec3f>& points, MapKind kind, const Path& path, double spacing_m) {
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
  return *std::min_element(best.begin(), best.end());
}

}  // namespace torrt::test
