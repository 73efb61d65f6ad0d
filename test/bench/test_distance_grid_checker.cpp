// The distance-grid backend: its clearance is a lower bound of the brute-force distance, at most
// two cell diagonals below it; accepted segments keep S by brute force; options are validated.
#include "support/oracle.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

namespace {

struct Campus {
  MapPtr map;
  CheckerOptions options;
};

const Campus& campus() {
  static const Campus c = [] {
    Campus x;
    x.map = test::campusMap();
    const MapAnalysis an = analyzeMap(*x.map, AnalysisOptions{});
    x.options.safe_distance_m = an.safe_distance_m;
    x.options.cspace = an.cspace;
    return x;
  }();
  return c;
}

void expectLowerBound(MapKind kind, double cell_m) {
  const auto& c = campus();
  CheckerOptions o = c.options;
  o.map_kind = kind;
  DistanceGridOptions g;
  g.cell_m = cell_m;
  auto cc = makeDistanceGridChecker(c.map, o, g);
  EXPECT_GT(cc->memoryBytes(), 0u);
  EXPECT_DOUBLE_EQ(cc->cellSize(), cell_m);
  const double slack = 2.0 * cell_m * std::sqrt(3.0) + (kind == MapKind::Airborne ? 0.5 : 0.0) + 1e-3;
  Rng rng(13);
  // Points in the map box and some beyond it (the grid's outside).
  Aabb wide = c.map->bounds();
  wide.min_m -= Vec3::Constant(20.0);
  wide.max_m += Vec3::Constant(20.0);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = uniformIn(rng, i % 4 == 0 ? wide : c.map->bounds());
    const double exact = test::bruteClearance(c.map->points(), kind, p);
    const double got = cc->clearance(p);
    EXPECT_LE(got, exact + 1e-6) << formatVec(p);
    if (c.map->bounds().contains(p)) {
      EXPECT_GE(got, exact - slack) << formatVec(p);
    }
  }
}

}  // namespace

TEST(DistanceGridChecker, ClearanceIsALowerBoundFull3d) { expectLowerBound(MapKind::Full3d, 0.5); }
TEST(DistanceGridChecker, ClearanceIsALowerBoundAirborne) { expectLowerBound(MapKind::Airborne, 1.0); }

TEST(DistanceGridChecker, AcceptedSegmentsKeepTheSafeDistanceByBruteForce) {
  const auto& c = campus();
  auto cc = makeDistanceGridChecker(c.map, c.options, DistanceGridOptions{});
  Rng rng(4);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 300 && accepted < 25; ++i) {
    const Vec3 a = uniformIn(rng, cc->cspace());
    const Vec3 b = a + 40.0 * Vec3(rng.normal(), rng.normal(), 0.3 * rng.normal()).normalized();
    if (!cc->cspace().contains(b)) continue;
    if (!cc->checkSegment(a, b).free) {
      ++rejected;
      continue;
    }
    ++accepted;
    const double brute = test::bruteMinClearance(c.map->points(), cc->mapKind(), {a, b}, 0.05, cc->safeDistance() + 1.0);
    EXPECT_GE(brute, cc->safeDistance() - 1e-6) << formatVec(a) << " -> " << formatVec(b);
  }
  EXPECT_GT(accepted, 5);
  EXPECT_GT(rejected, 5);
}

TEST(DistanceGridChecker, OptionsAreValidated) {
  const auto& c = campus();
  DistanceGridOptions g;
  g.cell_m = -1;
  EXPECT_THROW(makeDistanceGridChecker(c.map, c.options, g), InvalidArgument);
  g.cell_m = 0.01;  // far too fine for a 270 m map: refused, not allocated
  EXPECT_THROW(makeDistanceGridChecker(c.map, c.options, g), InvalidArgument);
  EXPECT_THROW(makeDistanceGridChecker(nullptr, c.options, DistanceGridOptions{}), InvalidArgument);
}
