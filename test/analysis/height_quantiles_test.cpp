// The analysis's one-pass height quantiles (src/analysis/point_passes.hpp) against
// nearestRankQuantile over all the heights: the same value for any order of the points (sorted
// either way, constant, random, ties) and any split between threads.
#include "analysis/point_passes.hpp"
#include "core/parallel.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace torrt;
using analysis_detail::HeightQuantiles;

namespace {

std::pair<double, double> onePass(const std::vector<float>& z, double q_low, double q_high, unsigned threads) {
  HeightQuantiles h(z.size(), q_low, q_high, threads);
  detail::runThreads(threads, [&](unsigned t) {
    auto visit = h.visitor(t);
    const detail::Share s = detail::shareOf(z.size(), t, threads);
    for (std::size_t k = s.lo; k < s.hi; ++k) visit(Vec3f(0.0f, 0.0f, z[k]));
  });
  return h.values();
}

std::pair<double, double> reference(const std::vector<float>& z, double q_low, double q_high) {
  const std::vector<double> all(z.begin(), z.end());
  return {nearestRankQuantile(all, q_low), nearestRankQuantile(all, q_high)};
}

}  // namespace

TEST(HeightQuantiles, EqualNearestRankQuantilesForAnyOrderAndSplit) {
  Rng rng(11);
  std::vector<std::vector<float>> orders;
  for (std::size_t n : {1u, 2u, 7u, 1000u, 54321u}) {
    std::vector<float> random(n);
    for (float& z : random) z = static_cast<float>(rng.uniform(-5.0, 40.0));
    std::vector<float> ascending = random, descending = random;
    std::sort(ascending.begin(), ascending.end());
    std::sort(descending.rbegin(), descending.rend());
    std::vector<float> ties(n);
    for (float& z : ties) z = static_cast<float>(rng.below(4));  // four heights, many equal
    orders.push_back(random);
    orders.push_back(ascending);
    orders.push_back(descending);
    orders.push_back(ties);
    orders.push_back(std::vector<float>(n, 2.5f));
  }
  for (const auto& z : orders)
    for (const auto& q : {std::pair<double, double>{0.001, 0.9999}, {0.0, 1.0}, {0.3, 0.5}})
      for (unsigned threads : {1u, 2u, 3u}) {
        const auto got = onePass(z, q.first, q.second, threads);
        const auto want = reference(z, q.first, q.second);
        EXPECT_EQ(got.first, want.first) << z.size() << " heights, q " << q.first << ", " << threads << " threads";
        EXPECT_EQ(got.second, want.second) << z.size() << " heights, q " << q.second << ", " << threads << " threads";
      }
}
