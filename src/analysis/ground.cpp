// The ground around a point (analysis/ground.hpp).
#include "torrt/analysis/ground.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>

namespace torrt {
namespace {

constexpr double kClassifiedRadiiM[] = {1.0, 2.0, 4.0, 8.0, 16.0};
constexpr std::size_t kClassifiedMinPoints = 3;
constexpr double kEstimatedRadiiM[] = {16.0, 32.0, 64.0};
constexpr std::size_t kEstimatedMinPoints = 16;
constexpr double kEstimatedQuantile = 0.02;

template <class P>
std::vector<double> heightsWithin(const std::vector<P>& pts, double x, double y, double r) {
  std::vector<double> z;
  for (const P& p : pts) {
    const double dx = double(p.x()) - x, dy = double(p.y()) - y;
    if (dx * dx + dy * dy <= r * r) z.push_back(double(p.z()));
  }
  return z;
}

// The nearest-rank q-quantile.
double quantile(std::vector<double>& z, double q) {
  const std::size_t k = std::min(z.size() - 1, static_cast<std::size_t>(std::floor(q * double(z.size()))));
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
  return z[k];
}

// The estimate of `rule` from the heights `z` within radius r: their q-quantile.
GroundEstimate estimate(std::vector<double>& z, double q, double r, const char* rule, const char* what) {
  GroundEstimate g;
  g.found = true;
  g.points = z.size();
  g.z_m = quantile(z, q);
  g.radius_m = r;
  g.rule = rule;
  char b[160];
  std::snprintf(b, sizeof b, "%s of the %zu points within %g m", what, g.points, r);
  g.description = b;
  return g;
}

}  // namespace

GroundEstimate classifiedGround(const std::vector<Vec3>& ground, double x, double y) {
  for (const double r : kClassifiedRadiiM) {
    std::vector<double> z = heightsWithin(ground, x, y, r);
    if (z.size() >= kClassifiedMinPoints)
      return estimate(z, 0.5, r, "classified", "the median height of the ground class (2)");
  }
  return GroundEstimate{};
}

GroundEstimate estimatedGround(const std::vector<Vec3f>& points, double x, double y) {
  for (const double r : kEstimatedRadiiM) {
    std::vector<double> z = heightsWithin(points, x, y, r);
    if (z.size() >= kEstimatedMinPoints)
      return estimate(z, kEstimatedQuantile, r, "estimated", "the 2nd-percentile height");
  }
  return GroundEstimate{};
}

std::vector<GroundEstimate> estimatedGround(const std::vector<Vec3f>& points, const std::vector<Vec3>& xy) {
  // The first radius for all of them at once: each point is tested against the places whose
  // bucket (cells of the radius) neighbours its own.
  const double r = kEstimatedRadiiM[0];
  std::vector<std::vector<double>> z(xy.size());
  std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets;
  const auto key = [](std::int64_t i, std::int64_t j) { return i * 2654435761LL + j; };
  const auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / r)); };
  for (std::size_t k = 0; k < xy.size(); ++k) buckets[key(cell(xy[k].x()), cell(xy[k].y()))].push_back(k);
  for (const Vec3f& p : points) {
    const std::int64_t ci = cell(p.x()), cj = cell(p.y());
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        const auto it = buckets.find(key(ci + di, cj + dj));
        if (it == buckets.end()) continue;
        for (const std::size_t k : it->second) {
          const double dx = double(p.x()) - xy[k].x(), dy = double(p.y()) - xy[k].y();
          if (dx * dx + dy * dy <= r * r) z[k].push_back(double(p.z()));
        }
      }
  }
  std::vector<GroundEstimate> out(xy.size());
  for (std::size_t k = 0; k < xy.size(); ++k) {
    if (z[k].size() < kEstimatedMinPoints) {
      out[k] = estimatedGround(points, xy[k].x(), xy[k].y());  // the larger radii, one by one
      continue;
    }
    out[k] = estimate(z[k], kEstimatedQuantile, r, "estimated", "the 2nd-percentile height");
  }
  return out;
}

}  // namespace torrt
