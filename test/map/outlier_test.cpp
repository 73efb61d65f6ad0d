// Statistical outlier removal against a brute-force oracle: every point's k nearest other points
// found by scanning all candidates within a window, the mean and sample standard deviation of the
// mean distances, and a point kept when its mean is not above mean + ratio x stddev.
#include "torrt/core/rng.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace torrt;

namespace {

struct Oracle {
  std::vector<double> mean_d;  ///< per point: the mean distance to its k nearest others
  double threshold = 0.0;
};

/// Exact k nearest neighbours by a sweep over x: every point within a window in x is a
/// candidate, and the window doubles until the k-th nearest is closer than it, so that no point
/// outside could be nearer.
Oracle bruteForce(const std::vector<Vec3f>& pts, int k, double ratio) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> by_x(n);
  std::iota(by_x.begin(), by_x.end(), std::size_t{0});
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return pts[a].x() < pts[b].x(); });
  std::vector<std::size_t> rank(n);
  for (std::size_t r = 0; r < n; ++r) rank[by_x[r]] = r;
  Oracle o;
  o.mean_d.resize(n);
  std::vector<double> d;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = pts[i].cast<double>();
    for (double window = 4.0;; window *= 2.0) {
      d.clear();
      for (std::size_t r = rank[i] + 1; r < n && pts[by_x[r]].x() - p.x() < window; ++r)
        d.push_back((pts[by_x[r]].cast<double>() - p).norm());
      for (std::size_t r = rank[i]; r-- > 0 && p.x() - pts[by_x[r]].x() < window;)
        d.push_back((pts[by_x[r]].cast<double>() - p).norm());
      if (d.size() < static_cast<std::size_t>(k)) continue;
      std::partial_sort(d.begin(), d.begin() + k, d.end());
      if (d[static_cast<std::size_t>(k) - 1] < window) break;
    }
    o.mean_d[i] = std::accumulate(d.begin(), d.begin() + k, 0.0) / k;
  }
  const double mean = std::accumulate(o.mean_d.begin(), o.mean_d.end(), 0.0) / double(n);
  double var = 0.0;
  for (const double m : o.mean_d) var += (m - mean) * (m - mean);
  o.threshold = mean + ratio * std::sqrt(var / double(n - 1));
  return o;
}

/// A rough surface (a jittered lattice of `side` x `side` points, 1 m apart, on a gentle slope)
/// with `noise` points scattered above it.
std::vector<Vec3f> roughSurface(int side, int noise, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3f> pts;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      const double x = i + 0.8 * (rng.uniform() - 0.5);  // drawn in sequence: x, y, z
      const double y = j + 0.8 * (rng.uniform() - 0.5);
      const double z = 0.02 * i + 0.3 * rng.uniform();
      pts.emplace_back(float(x), float(y), float(z));
    }
  for (int q = 0; q < noise; ++q) {
    const double x = side * rng.uniform();
    const double y = side * rng.uniform();
    const double z = 2.0 + 20.0 * rng.uniform();
    pts.emplace_back(float(x), float(y), float(z));
  }
  return pts;
}

void expectOracle(const std::vector<Vec3f>& pts, int k, double ratio) {
  CleaningOptions sor;
  sor.drop_duplicates = false;
  sor.remove_outliers = true;
  sor.outlier_neighbours = k;
  sor.outlier_std_ratio = ratio;
  const auto map = PointCloudMap::fromPoints(pts, sor, "t");
  const Oracle o = bruteForce(pts, k, ratio);
  // Kept points come out in input order: walk both lists. A point whose mean lies within 1e-5 of
  // the threshold may fall either way (float against double distances) and is not judged.
  std::size_t next = 0, undecided = 0, dropped = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool kept = next < map->size() && map->points()[next] == pts[i];
    if (kept)
      ++next;
    else
      ++dropped;
    if (std::abs(o.mean_d[i] - o.threshold) < 1e-5 * o.threshold) {
      ++undecided;
      continue;
    }
    EXPECT_EQ(kept, o.mean_d[i] <= o.threshold)
        << "point " << i << " mean " << o.mean_d[i] << " threshold " << o.threshold;
  }
  EXPECT_EQ(next, map->size()) << "a kept point is not one of the input's, in order";
  EXPECT_EQ(map->cleaning().outliers_dropped, dropped);
  EXPECT_LE(undecided, 2u);
  EXPECT_GT(dropped, 0u);
}

}  // namespace

TEST(OutlierRemoval, SmallCloudMatchesBruteForce) { expectOracle(roughSurface(50, 40, 11), 8, 1.0); }

// Large enough for the searches to split between threads.
TEST(OutlierRemoval, LargeCloudMatchesBruteForce) { expectOracle(roughSurface(340, 400, 12), 10, 2.0); }
