// The distance-grid backend: its clearance is a lower bound of the brute-force distance, at most
// two cell diagonals below it; accepted segments keep S by brute force; options are validated.
#include "support/oracle.hpp"
#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

namespace {

void expectLowerBound(MapKind kind, double cell_m) {
  const MapPtr map = test::campusMap();
  CheckerOptions o = test::campusOptions();
  o.map_kind = kind;
  DistanceGridOptions g;
  g.cell_m = cell_m;
  auto cc = makeDistanceGridChecker(map, o, g);
  EXPECT_GT(cc->memoryBytes(), 0u);
  EXPECT_DOUBLE_EQ(cc->cellSize(), cell_m);
  const double slack = 2.0 * cell_m * std::sqrt(3.0) + (kind == MapKind::Airborne ? 0.5 : 0.0) + 1e-3;
  Rng rng(13);
  // Points in the map box and some beyond it (the grid's outside).
  Aabb wide = map->bounds();
  wide.min_m -= Vec3::Constant(20.0);
  wide.max_m += Vec3::Constant(20.0);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = uniformIn(rng, i % 4 == 0 ? wide : map->bounds());
    const double exact = test::bruteClearance(map->points(), kind, p);
    const double got = cc->clearance(p);
    EXPECT_LE(got, exact + 1e-6) << formatVec(p);
    if (map->bounds().contains(p)) {
      EXPECT_GE(got, exact - slack) << formatVec(p);
    }
  }
}

}  // namespace

TEST(DistanceGridChecker, ClearanceIsALowerBoundFull3d) { expectLowerBound(MapKind::Full3d, 0.5); }
TEST(DistanceGridChecker, ClearanceIsALowerBoundAirborne) { expectLowerBound(MapKind::Airborne, 1.0); }

TEST(DistanceGridChecker, AcceptedSegmentsKeepTheSafeDistanceByBruteForce) {
  const MapPtr map = test::campusMap();
  const CheckerOptions& options = test::campusOptions();
  auto cc = makeDistanceGridChecker(map, options, DistanceGridOptions{});
  Rng rng(4);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 300 && accepted < 25; ++i) {
    const Vec3 a = uniformIn(rng, cc->cspace());
    const Vec3 b = a + 40.0 * normalVec(rng).cwiseProduct(Vec3(1, 1, 0.3)).normalized();
    if (!cc->cspace().contains(b)) continue;
    if (!cc->checkSegment(a, b).free) {
      ++rejected;
      continue;
    }
    ++accepted;
    const double brute = test::bruteMinClearance(map->points(), cc->mapKind(), {a, b}, 0.05, cc->safeDistance() + 1.0);
    EXPECT_GE(brute, cc->safeDistance() - 1e-6) << formatVec(a) << " -> " << formatVec(b);
  }
  EXPECT_GT(accepted, 5);
  EXPECT_GT(rejected, 5);
}

TEST(DistanceGridChecker, OptionsAreValidated) {
  const MapPtr map = test::campusMap();
  const CheckerOptions& options = test::campusOptions();
  DistanceGridOptions g;
  g.cell_m = -1;
  EXPECT_THROW(makeDistanceGridChecker(map, options, g), InvalidArgument);
  g.cell_m = 0.01;  // far too fine for a 270 m map: refused, not allocated
  EXPECT_THROW(makeDistanceGridChecker(map, options, g), InvalidArgument);
  EXPECT_THROW(makeDistanceGridChecker(nullptr, options, DistanceGridOptions{}), InvalidArgument);
}
