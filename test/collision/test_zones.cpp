// Keep-out and keep-in prisms as obstacles of the certified checker: zoneClearance against a
// brute-force distance to points filling the prism (or its outside), and the checker's segments
// against the same brute force.
#include "smoothing/sphere_world.hpp"
#include "support/oracle.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/collision/zones.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

using namespace torrt;

namespace {

// An L-shaped (non-convex) polygon, counter-clockwise, 10 x 10 m with a 5 x 5 m notch.
std::vector<Eigen::Vector2d> lShape() { return {{0, 0}, {10, 0}, {10, 5}, {5, 5}, {5, 10}, {0, 10}}; }

PrismZone zone(bool inclusion, double lo, double hi) {
  PrismZone z;
  z.inclusion = inclusion;
  z.ring_m = lShape();
  z.min_z_m = lo;
  z.max_z_m = hi;
  z.name = inclusion ? "keep-in" : "keep-out";
  return z;
}

// Inside the L by its own definition (two rectangles), not by insidePolygon.
bool inL(double x, double y) {
  return (x >= 0 && x <= 10 && y >= 0 && y <= 5) || (x >= 0 && x <= 5 && y >= 0 && y <= 10);
}

// Brute force: the distance from p to the points of a grid (step h) over [-6, 16]^2 x [zlo, zhi]
// that are in the forbidden set. Every grid point is in the set, so the answer is >= the true
// distance, and within h * sqrt(3) / 2 of it (plus the grid's reach) for points well inside the box.
std::vector<Vec3> forbiddenGrid(bool inclusion, double lo, double hi, double h) {
  std::vector<Vec3> out;
  for (int i = 0; i * h <= 22 + 1e-9; ++i)
    for (int j = 0; j * h <= 22 + 1e-9; ++j)
      for (int k = 0; k * h <= 18 + 1e-9; ++k) {
        const double x = -6 + i * h, y = -6 + j * h, z = -4 + k * h;
        const bool in_prism = inL(x, y) && z >= lo && z <= hi;
        if (in_prism != inclusion) out.emplace_back(x, y, z);  // exclusion: inside; inclusion: outside
      }
  return out;
}

double bruteForbidden(const std::vector<Vec3>& grid, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& q : grid) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

}  // namespace

TEST(Zones, ExclusionPrismDistanceIsExactAgainstBruteForce) {
  const double h = 0.25;
  const std::vector<Vec3> grid = forbiddenGrid(false, 2, 8, h);
  Rng rng(11);
  for (int i = 0; i < 60; ++i) {
    const Vec3 p(rng.uniform(-3, 13), rng.uniform(-3, 13), rng.uniform(-1, 11));
    const double c = zoneClearance({zone(false, 2, 8)}, p);
    const double brute = bruteForbidden(grid, p);
    EXPECT_LE(c, brute + 1e-9) << "never above the truth at " << p.transpose();
    EXPECT_GE(c, brute - h * std::sqrt(3.0) / 2 - 1e-9) << "tight at " << p.transpose();
    if (inL(p.x(), p.y()) && p.z() >= 2 && p.z() <= 8) {
      EXPECT_EQ(c, 0.0);
    }
  }
  // In the notch: the distance is to the inner corner's walls, not the bounding box (0).
  EXPECT_NEAR(zoneClearance({zone(false, 2, 8)}, Vec3(8, 8, 5)), 3.0, 1e-12);
  // Unbounded band: only the horizontal distance counts.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(zoneClearance({zone(false, -inf, inf)}, Vec3(13, 2, 1000)), 3.0, 1e-12);
}

TEST(Zones, InclusionPrismKeepsInsideAgainstBruteForce) {
  const double h = 0.25;
  const std::vector<Vec3> grid = forbiddenGrid(true, 1, 9, h);
  Rng rng(12);
  for (int i = 0; i < 60; ++i) {
    const Vec3 p(rng.uniform(-2, 12), rng.uniform(-2, 12), rng.uniform(0, 10));
    const double c = zoneClearance({zone(true, 1, 9)}, p);
    const double brute = bruteForbidden(grid, p);
    EXPECT_LE(c, brute + 1e-9) << p.transpose();
    // The grid's first outside points lie up to h beyond the boundary on each horizontal axis
    // (at the inner corner, on both) and h / 2 aside vertically: within 1.5 h of the truth.
    EXPECT_GE(c, brute - 1.5 * h - 1e-9) << p.transpose();
  }
  const ZoneProximity out = zoneProximity({zone(true, 1, 9)}, Vec3(8, 8, 5));
  EXPECT_EQ(out.clearance_m, 0.0);
  EXPECT_TRUE(out.inside) << "outside every inclusion zone";
  EXPECT_EQ(out.zone, 0);
  EXPECT_TRUE(std::isinf(zoneClearance({}, Vec3(0, 0, 0))));
}

TEST(Zones, ValidateNamesTheZone) {
  PrismZone z = zone(false, 5, 1);
  try {
    z.validate(3);
    FAIL() << "min_z_m > max_z_m accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("zones[3] 'keep-out'"), std::string::npos) << e.what();
  }
  z = zone(false, 1, 5);
  z.ring_m.resize(2);
  EXPECT_THROW(z.validate(0), InvalidArgument);
  CheckerOptions o = test::sphereWorldOptions(1.0, Aabb(Vec3(-50, -50, -50), Vec3(50, 50, 50)));
  o.zones = {z};
  EXPECT_THROW(o.validate(), InvalidArgument);
}

TEST(Zones, CheckerCertifiesSegmentsAgainstTheZonesByBruteForce) {
  // A world whose only obstacle is far away: every answer comes from the zone.
  auto far = std::make_shared<const test::SphereWorld>(
      std::vector<test::Ball>{}, std::vector<test::Block>{{Vec3(-100, -100, -100), Vec3(-90, -90, -90)}});
  CheckerOptions o = test::sphereWorldOptions(1.0, Aabb(Vec3(-20, -20, -20), Vec3(30, 30, 30)));
  o.zones = {zone(false, 2, 8)};
  const CollisionChecker cc(far, o);
  EXPECT_FALSE(cc.isFree(Vec3(2, 2, 5)));                              // inside the prism
  EXPECT_FALSE(cc.isFree(Vec3(10.5, 2, 5)));                           // 0.5 m from it
  EXPECT_TRUE(cc.isFree(Vec3(11.5, 2, 5)));                            // 1.5 m from it
  EXPECT_FALSE(cc.checkSegment(Vec3(-5, 2, 5), Vec3(15, 2, 5)).free);  // through it
  EXPECT_TRUE(cc.checkSegment(Vec3(-5, 2, 9.5), Vec3(15, 2, 9.5)).free) << "1.5 m above its top";
  EXPECT_TRUE(cc.checkSegment(Vec3(15, 7, 5), Vec3(6.5, 6.5, 5)).free) << "into the notch, >= 1.5 m from the walls";
  EXPECT_FALSE(cc.checkSegment(Vec3(15, 7, 5), Vec3(5.5, 7, 5)).free) << "0.5 m from the notch wall";
  EXPECT_FALSE(cc.checkSegment(Vec3(12, -3, 5), Vec3(6.5, 6.5, 5)).free) << "0.26 m from the corner (10, 0)";
  // Random segments: whatever the checker certifies keeps S = 1 from the prism (brute force).
  const std::vector<Vec3> grid = forbiddenGrid(false, 2, 8, 0.25);
  Rng rng(5);
  int certified = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 a(rng.uniform(-5, 15), rng.uniform(-5, 15), rng.uniform(-2, 12));
    const Vec3 b(rng.uniform(-5, 15), rng.uniform(-5, 15), rng.uniform(-2, 12));
    if (!cc.checkSegment(a, b).free) continue;
    ++certified;
    for (int k = 0; k <= 50; ++k) {
      const Vec3 p = a + (b - a) * (k / 50.0);
      EXPECT_GE(bruteForbidden(grid, p), 1.0 - 1e-9) << p.transpose();
    }
  }
  EXPECT_GT(certified, 20) << "the test must certify some segments";
}

TEST(Zones, KdTreeAirborneCheckerTakesTheZonesToo) {
  // The campus checker (kd-tree, airborne: the column pyramid answers) with a keep-out prism in
  // open air: a point 1 m from it is blocked whatever the map says.
  CheckerOptions o = test::campusOptions();
  PrismZone z;
  z.ring_m = {{100, 100}, {110, 100}, {110, 110}, {100, 110}};
  z.min_z_m = 40;
  z.max_z_m = 45;
  o.zones = {z};
  const CheckerPtr plain = test::campusChecker();
  const CheckerPtr zoned = makeKdTreeChecker(test::campusMap(), o);
  const Vec3 p(105, 105, 46);
  ASSERT_TRUE(plain->isFree(p)) << "open air without the zone";
  EXPECT_FALSE(zoned->isFree(p));
  EXPECT_NEAR(zoned->clearance(p), 1.0, 1e-12);
  EXPECT_NEAR(zoned->clearanceExact(p), 1.0, 1e-12);
  EXPECT_FALSE(zoned->checkSegment(Vec3(90, 105, 42), Vec3(120, 105, 42)).free);
}
