// The survey-scale paths of the map pipeline (duplicate filter, analysis, scene decimation, the
// clearance report) on clouds large enough that they run on two threads and in their bucketed or
// streamed forms, each checked against a plain reference: a set of seen points, the kd-tree's
// k-NN and radius counts over the same seeded subsample, a sort of all heights, a brute-force
// distance scan.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/analysis/path_clearance.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/core/stats.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/io/scene_html.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <set>
#include <string>
#include <tuple>

namespace torrt {
namespace {

/// A rolling terrain of n points over w x w m (z up to ~25 m), in a seeded order.
std::vector<Vec3f> terrain(std::size_t n, double w, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3f> pts(n);
  for (auto& p : pts) {
    const double x = rng.uniform(0.0, w), y = rng.uniform(0.0, w);
    const double z =
        5.0 * std::sin(x / 37.0) * std::cos(y / 23.0) + (rng.uniform() < 0.05 ? rng.uniform(0.0, 20.0) : 0.0);
    p = Vec3f(float(x), float(y), float(z));
  }
  return pts;
}

using Bits = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;
Bits bitsOf(const Vec3f& p) {
  std::uint32_t b[3];
  std::memcpy(b, p.data(), sizeof b);
  return {b[0], b[1], b[2]};
}

/// The map of pts keeps exactly the first of each set of bitwise equal points, in file order
/// (the reference: a set of the points seen); returns how many it dropped.
std::size_t expectFirstCopiesKept(const std::vector<Vec3f>& pts) {
  std::vector<Vec3f> expected;
  std::set<Bits> seen;
  for (const Vec3f& p : pts)
    if (seen.insert(bitsOf(p)).second) expected.push_back(p);
  const MapPtr map = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), CleaningOptions{}, "terrain");
  EXPECT_EQ(map->cleaning().duplicates_dropped, pts.size() - expected.size());
  EXPECT_EQ(map->size(), expected.size());
  for (std::size_t i = 0; i < std::min(expected.size(), map->size()); ++i) {
    EXPECT_EQ(bitsOf(map->points()[i]), bitsOf(expected[i])) << "kept point " << i;
    if (bitsOf(map->points()[i]) != bitsOf(expected[i])) break;
  }
  return pts.size() - expected.size();
}

TEST(SurveyScale, DuplicatesOfALargeMapDropAllButTheFirstInFileOrder) {
  std::vector<Vec3f> pts = terrain(1'300'000, 1000.0, 3);  // over 1 M kept: two threads
  Rng rng(4);
  for (std::size_t i = 1; i < pts.size(); i += 9) pts[i] = pts[rng.below(i)];  // a copy of an earlier point
  for (std::size_t i = 2; i < pts.size(); i += 101) pts[i] = pts[i - 1];       // and of the one before
  EXPECT_GT(expectFirstCopiesKept(pts), 100'000u);
}

TEST(SurveyScale, ACopiedPointThatCrowdsOneBucketIsDroppedLikeAnyOther) {
  // A third of the points are copies of one: its bucket overflows the room the filter first
  // gives each bucket, and the filter sizes the buckets by counting instead.
  std::vector<Vec3f> pts = terrain(1'100'000, 1000.0, 6);
  for (std::size_t i = 1; i < pts.size(); i += 3) pts[i] = pts[7];
  EXPECT_GT(expectFirstCopiesKept(pts), 360'000u);
}

/// The map's analysis equals the definition on its subsample: a seeded partial Fisher-Yates, then
/// each sample's k-NN and radius count by the kd-tree, and a sort of all heights.
void expectAnalysisIsTheKdTreeDefinition(const std::vector<Vec3f>& pts) {
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr map = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), keep, "terrain");
  AnalysisOptions opt;
  opt.seed = 11;
  opt.sample_fraction = 0.05;  // ~15 k samples: many in the sparse field
  const MapAnalysis a = analyzeMap(*map, opt);

  // The definition: a seeded partial Fisher-Yates, then each sample's k-NN and radius count.
  const std::size_t n = map->size();
  const std::size_t m =
      std::min(n, std::max<std::size_t>(std::size_t(std::ceil(opt.sample_fraction * double(n))), opt.min_samples));
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  Rng rng(opt.seed);
  for (std::size_t i = 0; i < m; ++i) std::swap(idx[i], idx[i + rng.below(n - i)]);
  idx.resize(m);
  std::vector<double> nn, dens;
  std::vector<int> ki;
  std::vector<float> kd;
  const double area = M_PI * opt.density_radius_m * opt.density_radius_m;
  std::size_t far = 0;
  for (std::size_t s : idx) {
    const Vec3 p = map->points()[s].cast<double>();
    map->knn(p, opt.k_neighbours + 1, ki, kd);
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < ki.size(); ++j)
      if (static_cast<std::size_t>(ki[j]) != s) d = std::min(d, std::sqrt(double(kd[j])));
    nn.push_back(d);
    far += d > opt.density_radius_m ? 1 : 0;
    const std::size_t c = map->radiusCount(p, opt.density_radius_m);
    dens.push_back(double(c - 1) / area);
  }
  ASSERT_GT(far, 50u);                                      // the reach passes ran
  ASSERT_EQ(*std::min_element(nn.begin(), nn.end()), 0.0);  // and duplicates were met
  double mean = 0.0;
  for (double d : dens) mean += d;
  mean /= double(dens.size());
  EXPECT_EQ(a.samples, m);
  EXPECT_EQ(a.density_ptsm2, mean);
  EXPECT_EQ(a.spacing.median_m, nearestRankQuantile(nn, 0.5));
  EXPECT_EQ(a.spacing.p90_m, nearestRankQuantile(nn, 0.9));
  EXPECT_EQ(a.spacing.p99_m, nearestRankQuantile(nn, 0.99));
  EXPECT_EQ(a.spacing.max_m, *std::max_element(nn.begin(), nn.end()));
  std::vector<double> zs;
  for (const Vec3f& p : map->points()) zs.push_back(p.z());
  EXPECT_EQ(a.ground_z_m, nearestRankQuantile(zs, 0.001));
  EXPECT_EQ(a.top_z_m, nearestRankQuantile(zs, 0.9999));
}

TEST(SurveyScale, AnalysisEqualsTheKdTreeDefinitionOnItsSubsample) {
  // Dense terrain, a sparse field whose points are farther apart than the density radius (their
  // nearest neighbour lies beyond it), and duplicates kept (spacing 0).
  std::vector<Vec3f> pts = terrain(300'000, 300.0, 5);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) pts.emplace_back(float(320.0 + 7.5 * i), float(7.5 * j), 1.0f);
  for (std::size_t i = 0; i < 3000; ++i) pts.push_back(pts[i * 50]);
  {
    SCOPED_TRACE("in a seeded order (every run spans the map)");
    expectAnalysisIsTheKdTreeDefinition(pts);
  }
  // In strips 10 m wide, as a scan's lines come: each run of points is local, and the passes for
  // the samples far from others read only the runs near them.
  std::stable_sort(pts.begin(), pts.end(), [](const Vec3f& a, const Vec3f& b) {
    return std::make_pair(std::floor(a.y() / 10.0f), a.x()) < std::make_pair(std::floor(b.y() / 10.0f), b.x());
  });
  SCOPED_TRACE("in strips");
  expectAnalysisIsTheKdTreeDefinition(pts);
}

TEST(SurveyScale, SceneOfALargeMapIsDecimatedInInputOrderAndSaysSo) {
  const std::vector<Vec3f> pts = terrain(1'200'000, 800.0, 7);
  const SceneCloud a = decimateScene(pts, 100'000), b = decimateScene(pts, 100'000);
  ASSERT_LE(a.points_m.size(), 100'000u);
  EXPECT_GT(a.points_m.size(), 50'000u);  // the grid is not coarser than it needs to be by far
  EXPECT_EQ(a.total, pts.size());
  EXPECT_EQ(a.points_m, b.points_m);
  // Every kept point is an input point, and they come in input order.
  std::size_t j = 0;
  for (const Vec3f& q : a.points_m) {
    while (j < pts.size() && pts[j] != q) ++j;
    ASSERT_LT(j, pts.size()) << "a kept point is not an input point in order";
    ++j;
  }
  const MapPtr map = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), CleaningOptions{}, "terrain");
  const std::string ply = scenePly(*map, {}, 0.1, 100'000);
  EXPECT_NE(ply.find("comment map decimated: " + std::to_string(a.points_m.size()) + " of " +
                     std::to_string(map->size()) + " points"),
            std::string::npos);
  EXPECT_NE(ply.find("element vertex " + std::to_string(a.points_m.size()) + "\n"), std::string::npos);
  const std::string small = scenePly(*map, {}, 0.1, map->size());
  EXPECT_EQ(small.find("decimated"), std::string::npos);
}

TEST(SurveyScale, ClearanceReportOfALargeMapIsTheBruteForceDistance) {
  const std::vector<Vec3f> pts = terrain(1'100'000, 1000.0, 9);
  const MapPtr map = PointCloudMap::fromLocalPoints(pts, Vec3::Zero(), CleaningOptions{}, "terrain");
  const Path path = {Vec3(100, 100, 30), Vec3(400, 350, 12), Vec3(420, 700, 9), Vec3(800, 820, 26)};
  Aabb region;
  for (const Vec3& p : path) region.extend(p);
  const ClearanceIndex index(*map, MapKind::Airborne, region);
  const PathClearance c = index.path(path);
  // The closest point of the polyline found, and the true distance there, by scanning every point.
  EXPECT_NEAR(c.clearance_m, test::bruteClearance(map->points(), MapKind::Airborne, c.at), 1e-9);
  // And nothing along the path is closer (sampled every 0.5 m).
  EXPECT_GE(test::bruteMinClearance(map->points(), MapKind::Airborne, path, 0.5, 50.0), c.clearance_m - 1e-9);
}

}  // namespace
}  // namespace torrt

namespace torrt {
namespace {

/// A binary PLY of double points.
std::string doublePly(const std::vector<Vec3>& pts) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(pts.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  for (const Vec3& p : pts) s.append(reinterpret_cast<const char*>(p.data()), 24);
  return s;
}

/// Each map point is its file point less the map's offset, rounded to float once, in file order.
void expectLocalPointsOf(const MapPtr& map, const std::vector<Vec3>& file) {
  ASSERT_EQ(map->size(), file.size());
  for (std::size_t i = 0; i < file.size(); ++i)
    ASSERT_EQ(map->points()[i], (file[i] - map->offset()).cast<float>()) << "point " << i;
}

TEST(SurveyScale, LocalPointsAreExactWhetherTheFirstPointGivesTheOriginOrNot) {
  const std::string dir = test::tempDir("survey_origin");
  Rng rng(12);
  // UTM-like: the first point lies two kilometres east of the map's westernmost, so the origin a
  // first point suggests is not the map's (the body is decoded again); and a local map, whose
  // origin any point gives (decoded once).
  std::vector<Vec3> utm, local;
  for (int i = 0; i < 5000; ++i) {
    utm.emplace_back(432500.0 + rng.uniform(-2400.0, 400.0), 5412000.0 + rng.uniform(0.0, 900.0),
                     rng.uniform(0.0, 40.0));
    local.emplace_back(rng.uniform(0.0, 900.0), rng.uniform(0.0, 900.0), rng.uniform(0.0, 40.0));
  }
  utm[0] = Vec3(432500.0, 5412100.0, 3.0);
  const auto write = [&](const std::string& name, const std::vector<Vec3>& pts) {
    const std::string f = dir + "/" + name;
    std::ofstream(f, std::ios::binary) << doublePly(pts);
    return f;
  };
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr u = loadMap({write("utm.ply", utm)}, keep, MapReadOptions{});
  EXPECT_EQ(u->offset(), Vec3(430000.0, 5412000.0, 0.0));
  expectLocalPointsOf(u, utm);
  const MapPtr l = loadMap({write("local.ply", local)}, keep, MapReadOptions{});
  EXPECT_EQ(l->offset(), Vec3::Zero());
  expectLocalPointsOf(l, local);
  // Tiles: the second one holds the map's minimum.
  const std::vector<Vec3> east(utm.begin(), utm.begin() + 2500), west(utm.begin() + 2500, utm.end());
  std::vector<Vec3> both = east;
  both.insert(both.end(), west.begin(), west.end());
  const MapPtr t = loadMap({write("east.ply", east), write("west.ply", west)}, keep, MapReadOptions{});
  expectLocalPointsOf(t, both);
}

}  // namespace
}  // namespace torrt
