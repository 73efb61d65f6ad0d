// PointCloudMap: cleaning counts, the UTM offset, and kd-tree queries against brute force;
// the campus generator: deterministic, paper-sized.
#include "support/oracle.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/map/scene_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

TEST(Map, CleaningCountsDuplicatesAndNonFinite) {
  std::vector<Vec3> pts = {{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {std::nan(""), 0, 0}, {1, 1, 1}, {2, 2, 2}};
  auto m = PointCloudMap::fromPoints(pts, CleaningOptions{}, "t", 3);
  EXPECT_EQ(m->size(), 3u);
  EXPECT_EQ(m->cleaning().duplicates_dropped, 2u);
  EXPECT_EQ(m->cleaning().non_finite_dropped, 4u);  // 3 from the loader + 1 here
  EXPECT_EQ(m->cleaning().points_kept, 3u);
  CleaningOptions keep;
  keep.drop_duplicates = false;
  EXPECT_EQ(PointCloudMap::fromPoints(pts, keep, "t")->size(), 5u);
}

TEST(Map, RunBoxesAreTheTightBoxesOfEachRunAndMakeTheBounds) {
  // 2.5 runs of random points and a seventh of them copies, on one thread, and on two from 1 M
  // points (made and boxed as the copies are dropped); and without the duplicate filter.
  for (std::size_t n : {std::size_t{2} * PointCloudMap::kRunLength + 1000, std::size_t{1'300'003}}) {
    Rng rng(n);
    std::vector<Vec3f> pts(n);
    for (Vec3f& p : pts) p = uniformVec(rng, Vec3(-50, 0, -3), Vec3(80, 40, 30)).cast<float>();
    for (std::size_t i = 5; i < n; i += 7) pts[i] = pts[rng.below(i)];  // copies, dropped as the runs are made
    const auto m = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), CleaningOptions{}, "t");
    ASSERT_GT(m->cleaning().duplicates_dropped, n / 8);
    const std::vector<Aabb>& runs = m->runBoxes();
    ASSERT_EQ(runs.size(), (m->size() + PointCloudMap::kRunLength - 1) / PointCloudMap::kRunLength);
    Aabb all;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      Aabb want;  // the box of the run's points, one by one
      for (std::size_t k = r * PointCloudMap::kRunLength; k < std::min(m->size(), (r + 1) * PointCloudMap::kRunLength);
           ++k)
        want.extend(m->points()[k].cast<double>());
      ASSERT_EQ(runs[r].min_m, want.min_m) << "run " << r << " of " << n << " points";
      ASSERT_EQ(runs[r].max_m, want.max_m) << "run " << r << " of " << n << " points";
      all.extend(want);
    }
    EXPECT_EQ(m->bounds().min_m, all.min_m);
    EXPECT_EQ(m->bounds().max_m, all.max_m);
    CleaningOptions keep;
    keep.drop_duplicates = false;
    const auto k = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), keep, "t");
    ASSERT_EQ(k->runBoxes().size(), (n + PointCloudMap::kRunLength - 1) / PointCloudMap::kRunLength);
    const std::size_t last = k->runBoxes().size() - 1;
    Aabb want;
    for (std::size_t i = last * PointCloudMap::kRunLength; i < n; ++i) want.extend(pts[i].cast<double>());
    EXPECT_EQ(k->runBoxes()[last].min_m, want.min_m);
    EXPECT_EQ(k->runBoxes()[last].max_m, want.max_m);
  }
}

TEST(Map, IsolatedPointsAreKeptByDefault) {
  // A wire or a pole top far from everything else must stay an obstacle.
  std::vector<Vec3f> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(float(i % 10), float(i / 10), 0.0f);
  pts.emplace_back(5.0f, 5.0f, 30.0f);
  EXPECT_EQ(PointCloudMap::fromPoints(pts, CleaningOptions{}, "t")->size(), 101u);
  CleaningOptions sor;
  sor.remove_outliers = true;
  auto m = PointCloudMap::fromPoints(pts, sor, "t");
  EXPECT_EQ(m->cleaning().outliers_dropped, 1u);
}

TEST(Map, VoxelDownsamplingIsOptIn) {
  std::vector<Vec3f> pts;
  for (int i = 0; i < 1000; ++i)
    pts.emplace_back(0.01f * float(i % 10), 0.01f * float(i / 10 % 10), 0.01f * float(i / 100));
  CleaningOptions v;
  v.voxel_size_m = 1.0;
  auto m = PointCloudMap::fromPoints(pts, v, "t");
  EXPECT_EQ(m->size(), 1u);
  EXPECT_EQ(m->cleaning().voxel_merged, 999u);
}

TEST(Map, EmptyOrAllNonFiniteThrows) {
  EXPECT_THROW(PointCloudMap::fromPoints(std::vector<Vec3>{}, CleaningOptions{}, "t"), MapError);
  EXPECT_THROW(PointCloudMap::fromPoints(std::vector<Vec3>{{std::nan(""), 0, 0}}, CleaningOptions{}, "t"), MapError);
}

TEST(Map, UtmCoordinatesGetARoundOffset) {
  std::vector<Vec3> pts = {{512022.47, 5403117.5, 302.1}, {512030.25, 5403120.5, 310.7}};
  auto m = PointCloudMap::fromPoints(pts, CleaningOptions{}, "utm");
  EXPECT_EQ(m->offset(), Vec3(512000, 5403000, 0));
  EXPECT_NEAR(m->toFile(m->points()[1].cast<double>()).y(), 5403120.5, 1e-3);
  EXPECT_NEAR(m->nearestDistance(m->toLocal(Vec3(512030.25, 5403120.5, 311.7))), 1.0, 1e-4);
}

TEST(Map, KdTreeQueriesMatchBruteForce) {
  Rng rng(4);
  std::vector<Vec3f> pts;
  for (int i = 0; i < 2000; ++i)
    pts.emplace_back(float(rng.uniform(0, 10)), float(rng.uniform(0, 10)), float(rng.uniform(0, 10)));
  auto m = PointCloudMap::fromPoints(pts, CleaningOptions{}, "r");
  std::vector<int> idx;
  std::vector<float> d2;
  for (int t = 0; t < 200; ++t) {
    const Vec3 p = uniformVec(rng, Vec3(-2, -2, -2), Vec3(12, 12, 12));
    std::vector<double> all;
    for (const auto& q : m->points()) all.push_back((q.cast<double>() - p).norm());
    std::sort(all.begin(), all.end());
    EXPECT_NEAR(m->nearestDistance(p), all[0], 1e-5);
    m->knn(p, 5, idx, d2);
    ASSERT_EQ(idx.size(), 5u);
    for (int k = 0; k < 5; ++k)
      EXPECT_NEAR(std::sqrt(d2[static_cast<std::size_t>(k)]), all[static_cast<std::size_t>(k)], 1e-4);
    const std::size_t within =
        static_cast<std::size_t>(std::count_if(all.begin(), all.end(), [](double d) { return d <= 1.5; }));
    EXPECT_NEAR(double(m->radiusCount(p, 1.5)), double(within), 1.0);  // float rounding at the boundary
  }
}

TEST(Map, NonFiniteQueriesThrowInsteadOfAsserting) {
  auto m = PointCloudMap::fromPoints(std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}}, CleaningOptions{}, "t");
  EXPECT_THROW(m->nearestDistance(Vec3(std::nan(""), 0, 0)), InvalidArgument);
  EXPECT_THROW(m->nearestDistance(Vec3(1e300, 0, 0)), InvalidArgument);
  EXPECT_THROW(m->radiusCount(Vec3(0, 0, 0), -1.0), InvalidArgument);
}

TEST(Generator, DeterministicAndPaperSized) {
  const auto a = generateCampus();
  const auto b = generateCampus();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  EXPECT_GT(a.size(), 300000u);
  EXPECT_LT(a.size(), 500000u);
  Aabb box;
  for (const auto& p : a) box.extend(p.cast<double>());
  EXPECT_NEAR(box.size().x(), 270, 3);
  EXPECT_NEAR(box.size().y(), 270, 3);
  EXPECT_NEAR(box.size().z(), 53, 3);
  CampusOptions o;
  o.seed = 5;
  EXPECT_FALSE(std::equal(a.begin(), a.begin() + 1000, generateCampus(o).begin()));
}
