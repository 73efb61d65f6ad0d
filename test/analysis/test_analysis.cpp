// Algorithm 3 on synthetic clouds of known density, and on every real map.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "torrt/collision/checker_options.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/stats.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

namespace {
MapPtr plane(double spacing, double size, double jitter, std::uint64_t seed = 1) {
  Rng rng(seed);
  std::vector<Vec3f> pts;
  for (double x = 0; x < size; x += spacing)
    for (double y = 0; y < size; y += spacing)
      pts.emplace_back(float(x + jitter * rng.uniform(-0.5, 0.5) * spacing),
                       float(y + jitter * rng.uniform(-0.5, 0.5) * spacing), float(0.02 * rng.normal()));
  return PointCloudMap::fromPoints(pts, CleaningOptions{}, "plane");
}
}  // namespace

TEST(Analysis, DensityOfAKnownPlane) {
  // 0.5 m grid: 4 pts/m^2 (medium); 0.25 m: 16 pts/m^2 (extremely dense).
  for (const auto& [spacing, density, cls] :
       {std::tuple{0.5, 4.0, DensityClass::Medium}, std::tuple{0.25, 16.0, DensityClass::ExtremelyDense},
        std::tuple{1.2, 1.0 / 1.44, DensityClass::Sparse}}) {
    const MapAnalysis a = analyzeMap(*plane(spacing, 120, 0.3), AnalysisOptions{});
    // r = 2 m holds only ~9 points at 1.2 m spacing: the estimate is then within ~12 % (edges, discreteness).
    EXPECT_NEAR(a.density_ptsm2, density, 0.12 * density) << spacing;
    EXPECT_EQ(a.density_class, cls) << spacing;
    EXPECT_TRUE(a.ok);
    EXPECT_NEAR(a.spacing.median_m, spacing, 0.35 * spacing);
  }
}

TEST(Analysis, SubsampleIsOnePercentWithAMinimum) {
  const MapAnalysis a = analyzeMap(*plane(0.25, 120, 0.3), AnalysisOptions{});
  EXPECT_EQ(a.samples, std::max<std::size_t>(2000, (a.points + 99) / 100));
  const MapAnalysis b = analyzeMap(*plane(2.0, 40, 0.3), AnalysisOptions{});
  EXPECT_EQ(b.samples, b.points);  // fewer points than the minimum: all of them
}

TEST(Analysis, TooSparseFails) {
  const MapAnalysis a = analyzeMap(*plane(3.0, 300, 0.3), AnalysisOptions{});  // 0.11 pts/m^2
  EXPECT_FALSE(a.ok);
  EXPECT_EQ(a.density_class, DensityClass::TooSparse);
  EXPECT_NE(a.failure.find("lower bound"), std::string::npos);
}

TEST(Analysis, StepSizeAndCSpaceRules) {
  const MapAnalysis a = analyzeMap(*test::campusMap(), AnalysisOptions{});
  // Campus spacing is fine: the outdoor floor S = 3 m applies, StepSize = S / 0.6 = 5 m (the paper's values).
  EXPECT_DOUBLE_EQ(a.safe_distance_m, 3.0);
  EXPECT_DOUBLE_EQ(a.step_size_m, 5.0);
  EXPECT_GT(a.cspace.max_m.z(), a.top_z_m + a.safe_distance_m);  // room to fly over the tallest block
  EXPECT_NEAR(a.cspace.min_m.z(), a.ground_z_m + a.safe_distance_m, 1e-9);
  AnalysisOptions o;
  o.ceiling_m = 20.0;
  o.safe_distance_m = 2.0;
  const MapAnalysis b = analyzeMap(*test::campusMap(), o);
  EXPECT_DOUBLE_EQ(b.cspace.max_m.z(), 20.0);
  EXPECT_DOUBLE_EQ(b.step_size_m, 2.0 / 0.6);
  o.ceiling_m = -5.0;
  EXPECT_FALSE(analyzeMap(*test::campusMap(), o).ok);
}

TEST(Analysis, StepSizeSafeDistanceAndCeilingAreCheckedAgainstTheMap) {
  using Field = MapRelativeProblem::Field;
  const MapPtr m = test::campusMap();
  const double diag = m->bounds().size().norm(), top = m->toFile(m->bounds().max_m).z();
  AnalysisOptions o;
  o.step_size_m = diag;
  o.safe_distance_m = 0.5 * diag;
  o.ceiling_m = top + 1000.0;
  EXPECT_EQ(mapRelativeProblem(*m, o).field, Field::None);  // each at its limit: accepted
  EXPECT_EQ(mapRelativeProblem(*m, o).what, "");
  o.ceiling_m = top + 1000.5;
  EXPECT_EQ(mapRelativeProblem(*m, o).field, Field::Ceiling);
  o.safe_distance_m = 0.5 * diag + 0.01;
  EXPECT_EQ(mapRelativeProblem(*m, o).field, Field::SafeDistance);  // the first that fails
  o.step_size_m = diag + 0.01;
  const MapRelativeProblem p = mapRelativeProblem(*m, o);
  EXPECT_EQ(p.field, Field::StepSize);
  EXPECT_EQ(p.what, "m is larger than the map (diagonal " + std::to_string(static_cast<long>(std::ceil(diag))) + " m)");
}

TEST(Analysis, GivenBoundsAreTheCSpaceWithinTheScannedFootprint) {
  const MapPtr m = test::campusMap();
  const Aabb fp(m->toFile(m->bounds().min_m), m->toFile(m->bounds().max_m));
  AnalysisOptions o;
  o.map_kind = MapKind::Full3d;
  // Inside the footprint, with the top far above the map: accepted as given.
  const Aabb inner(fp.min_m + Vec3(10, 10, 0), Vec3(fp.max_m.x() - 10, fp.max_m.y() - 10, fp.max_m.z() + 500));
  EXPECT_EQ(boundsProblem(*m, inner, false, "--bounds"), "");
  o.bounds_m = inner;
  const MapAnalysis a = analyzeMap(*m, o);
  EXPECT_EQ(m->toFile(a.cspace.min_m), inner.min_m);
  EXPECT_EQ(m->toFile(a.cspace.max_m), inner.max_m);
  // Past the footprint in x: refused, naming the box and the footprint; fine as known space.
  const Aabb wide(fp.min_m - Vec3(5, 0, 0), fp.max_m);
  const std::string why = boundsProblem(*m, wide, false, "--bounds");
  EXPECT_NE(why.find("--bounds"), std::string::npos) << why;
  EXPECT_NE(why.find("footprint"), std::string::npos) << why;
  EXPECT_EQ(boundsProblem(*m, wide, true, "--bounds"), "");
  // Airborne: the floor stays S over the ground whatever the box says.
  o.map_kind = MapKind::Airborne;
  o.bounds_m = Aabb(inner.min_m - Vec3(0, 0, 100), inner.max_m);
  const MapAnalysis b = analyzeMap(*m, o);
  EXPECT_NEAR(b.cspace.min_m.z(), b.ground_z_m + b.safe_distance_m, 1e-9);
  o.bounds_m = Aabb(inner.max_m, inner.min_m);
  EXPECT_THROW(analyzeMap(*m, o), InvalidArgument);
}

TEST(Analysis, SeededAndReproducible) {
  AnalysisOptions o;
  o.seed = 3;
  const MapAnalysis a = analyzeMap(*test::campusMap(), o), b = analyzeMap(*test::campusMap(), o);
  EXPECT_EQ(a.density_ptsm2, b.density_ptsm2);
  EXPECT_EQ(a.spacing.p99_m, b.spacing.p99_m);
}

TEST(Analysis, BadOptionsNameTheField) {
  AnalysisOptions o;
  o.safe_ratio = 0.9;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("safe_ratio"), std::string::npos);
  }
}

TEST(Analysis, EveryRealMapAnalyses) {
  TORRT_REQUIRE_REAL_MAPS();
  for (const char* f : {"ahn3_delft_merged.ply", "TO_core_last_zoom.ply", "CSite3_orig-utm.pcd", "CSite1_red1-utm.pcd",
                        "autzen_trim.ply"}) {
    auto map = test::realMap(f);
    ASSERT_TRUE(map);
    const MapAnalysis a = analyzeMap(*map, AnalysisOptions{});
    EXPECT_TRUE(a.ok) << f << ": " << a.failure;
    EXPECT_GE(a.safe_distance_m, 3.0) << f;
    EXPECT_LE(a.safe_distance_m, 10.0) << f;
    EXPECT_NEAR(a.step_size_m * 0.6, a.safe_distance_m, 1e-9);
    EXPECT_GT(a.cspace.max_m.z() - a.cspace.min_m.z(), 2 * a.safe_distance_m) << f;
  }
}

TEST(Stats, NearestRankAndInterpolatedQuantilesKeepTheirRules) {
  const std::vector<double> v = {4, 1, 3, 2};
  // Nearest rank: the sample of rank round(q (n - 1)).
  EXPECT_EQ(nearestRankQuantile(v, 0.5), 3.0);  // round(1.5) = 2 -> 3
  EXPECT_EQ(nearestRankQuantile(v, 0.0), 1.0);
  EXPECT_EQ(nearestRankQuantile(v, 1.0), 4.0);
  EXPECT_EQ(nearestRankQuantile({}, 0.5), 0.0);
  // Interpolated: between the samples around q (n - 1), over the finite values.
  EXPECT_DOUBLE_EQ(interpolatedQuantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(interpolatedQuantile({1, 2, std::nan(""), 3, INFINITY}, 0.75), 2.5);
  EXPECT_TRUE(std::isnan(interpolatedQuantile({std::nan("")}, 0.5)));
}

TEST(Analysis, CheckerOptionsFollowTheAnalysis) {
  AnalysisOptions o;
  o.map_kind = MapKind::Full3d;
  o.safe_distance_m = 1.25;
  const MapAnalysis a = analyzeMap(*plane(0.5, 60, 0.3), o);
  ASSERT_TRUE(a.ok) << a.failure;
  const CheckerOptions c = checkerOptions(a);
  EXPECT_EQ(c.safe_distance_m, 1.25);
  EXPECT_EQ(c.map_kind, MapKind::Full3d);
  EXPECT_EQ(c.cspace.min_m, a.cspace.min_m);
  EXPECT_EQ(c.cspace.max_m, a.cspace.max_m);
}
