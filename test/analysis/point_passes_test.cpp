// The analysis's point passes (src/analysis/point_passes.hpp): the one-pass height quantiles
// against nearestRankQuantile over all the heights, for any order of the points (sorted either
// way, constant, random, ties) and any split between threads; and the sample pass that reads
// only the runs near its samples against the same pass over every point.
#include "analysis/point_passes.hpp"
#include "core/parallel.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/stats.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace torrt;
using analysis_detail::HeightQuantiles;
using analysis_detail::SampleStats;
using analysis_detail::sampleStats;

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

TEST(SampleStats, ReadingOnlyTheRunsNearTheSamplesChangesNothing) {
  // Each run of the map is a 9 x 9 m tile of random points (the tiles in a seeded order), so a
  // run's box is local and most runs lie away from the few samples of a pass.
  constexpr std::size_t kRun = PointCloudMap::kRunLength;
  Rng rng(3);
  std::vector<std::pair<int, int>> tiles;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 7; ++i) tiles.emplace_back(i, j);
  for (std::size_t i = tiles.size() - 1; i > 0; --i) std::swap(tiles[i], tiles[rng.below(i + 1)]);
  std::vector<Vec3f> pts;
  for (const auto& [ti, tj] : tiles)
    for (std::size_t k = 0; k < kRun; ++k)
      pts.push_back(uniformVec(rng, Vec3(9.0 * ti, 9.0 * tj, 0), Vec3(9.0 * ti + 9, 9.0 * tj + 9, 4)).cast<float>());
  pts.resize(pts.size() - kRun / 2);  // the last run is half full
  const MapPtr map = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), CleaningOptions{}, "tiles");
  const auto nothing = [](unsigned) { return [](const Vec3f&) {}; };
  for (double r : {0.3, 2.0, 8.0, 20.0})
    for (std::size_t m : {1u, 3u, 40u})
      for (unsigned threads : {1u, 2u}) {
        std::vector<std::size_t> samples(m);
        for (std::size_t& s : samples) s = rng.below(map->size());
        const SampleStats all = sampleStats(map->points(), map->bounds(), samples, r, threads, nothing);
        const SampleStats near =
            sampleStats(map->points(), map->bounds(), samples, r, threads, nothing, &map->runBoxes());
        EXPECT_EQ(near.count, all.count) << "r " << r << ", " << m << " samples, " << threads << " threads";
        EXPECT_EQ(near.nn_d2, all.nn_d2) << "r " << r << ", " << m << " samples, " << threads << " threads";
      }
}
