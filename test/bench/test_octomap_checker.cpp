// The OctoMap backend: certified like the kd-tree backend. Its clearance is never above
// the brute-force distance and at most a few leaf diagonals below it; every segment it accepts
// keeps S by brute force; options are validated.
#include "support/oracle.hpp"
#include "torrt/collision/octomap_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

namespace {

void expectLowerBound(MapKind kind, double resolution_m) {
  const MapPtr map = test::campusMap();
  CheckerOptions o = test::campusOptions();
  o.map_kind = kind;
  OctomapOptions oo;
  oo.resolution_m = resolution_m;
  auto cc = makeOctomapChecker(map, o, oo);
  EXPECT_GT(cc->leafCount(), 0u);
  EXPECT_GT(cc->memoryBytes(), 0u);
  const double cap = 4.0 * o.safe_distance_m;
  // A pruned leaf can be a few levels above the finest: allow that in the tightness check.
  const double slack = 4.0 * resolution_m * std::sqrt(3.0) + (kind == MapKind::Airborne ? 0.5 : 0.0);
  Rng rng(5);
  int near = 0;
  for (int i = 0; i < 150; ++i) {
    const Vec3 p = uniformIn(rng, map->bounds());
    const double exact = test::bruteClearance(map->points(), kind, p);
    const double c = cc->clearance(p);
    EXPECT_LE(c, exact + 1e-6) << formatVec(p);
    if (exact < cap - slack) {
      ++near;
      EXPECT_GE(c, exact - slack) << formatVec(p);
    }
  }
  EXPECT_GT(near, 20);
}

}  // namespace

TEST(OctomapChecker, ClearanceIsALowerBoundFull3d) { expectLowerBound(MapKind::Full3d, 0.25); }
TEST(OctomapChecker, ClearanceIsALowerBoundAirborne) { expectLowerBound(MapKind::Airborne, 0.5); }

TEST(OctomapChecker, AcceptedSegmentsKeepTheSafeDistanceByBruteForce) {
  const MapPtr map = test::campusMap();
  const CheckerOptions& options = test::campusOptions();
  OctomapOptions oo;
  oo.resolution_m = 0.5;
  auto cc = makeOctomapChecker(map, options, oo);
  Rng rng(9);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 200 && accepted < 25; ++i) {
    const Vec3 a = uniformIn(rng, cc->cspace());
    const Vec3 b = a + 40.0 * normalVec(rng).cwiseProduct(Vec3(1, 1, 0.3)).normalized();
    if (!cc->cspace().contains(b)) continue;
    const SegmentCheck sc = cc->checkSegment(a, b);
    if (!sc.free) {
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

TEST(OctomapChecker, OptionsAreValidated) {
  const MapPtr map = test::campusMap();
  const CheckerOptions& options = test::campusOptions();
  OctomapOptions oo;
  oo.resolution_m = -1;
  EXPECT_THROW(makeOctomapChecker(map, options, oo), InvalidArgument);
  oo.resolution_m = 0.25;
  oo.search_cap_m = -2;
  EXPECT_THROW(makeOctomapChecker(map, options, oo), InvalidArgument);
  EXPECT_THROW(makeOctomapChecker(nullptr, options, OctomapOptions{}), InvalidArgument);
}
