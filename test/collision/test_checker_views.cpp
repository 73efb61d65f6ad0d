// The checker over a user's own obstacle model (a DistanceBackend), its inflated() view, its
// certifiedPrefix(), and the factories' argument checks.
#include "smoothing/sphere_world.hpp"
#include "support/oracle.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/collision/octomap_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/smoothing/shortcut.hpp"

#include <gtest/gtest.h>

#include <memory>

using namespace torrt;
using test::Block;
using test::SphereWorld;

namespace {

/// A wall filling y >= 2 (|x|, |z| <= 100): a point at y = 0 has clearance 2.
std::shared_ptr<const SphereWorld> wallAtY2() {
  return std::make_shared<const SphereWorld>(std::vector<test::Ball>{},
                                             std::vector<Block>{{Vec3(-100, 2, -100), Vec3(100, 10, 100)}});
}

CheckerOptions wallOptions(double safe_m, double min_advance_ratio) {
  CheckerOptions o = test::sphereWorldOptions(safe_m, Aabb(Vec3(-50, -50, -50), Vec3(50, 1.99, 50)));
  o.min_advance_ratio = min_advance_ratio;
  return o;
}

}  // namespace

TEST(CheckerViews, FactoriesRejectANullMapOrBackend) {
  CheckerOptions o;
  EXPECT_THROW(makeKdTreeChecker(nullptr, o), InvalidArgument);
  EXPECT_THROW(makeDistanceGridChecker(nullptr, o), InvalidArgument);
  EXPECT_THROW(makeOctomapChecker(nullptr, o), InvalidArgument);
  EXPECT_THROW(CollisionChecker(nullptr, wallOptions(1.0, 0.01)), InvalidArgument);
  // Without a map, the C-space must be given and there are no surface columns.
  o.map_kind = MapKind::Full3d;
  EXPECT_THROW(CollisionChecker(wallAtY2(), o), InvalidArgument);
  CheckerOptions airborne = wallOptions(1.0, 0.01);
  airborne.map_kind = MapKind::Airborne;
  EXPECT_THROW(CollisionChecker(wallAtY2(), airborne), InvalidArgument);
  CheckerOptions bad = wallOptions(1.0, 0.01);
  bad.safe_distance_m = -1.0;
  EXPECT_THROW(CollisionChecker(wallAtY2(), bad), InvalidArgument);
}

TEST(CheckerViews, AUserBackendIsCheckedLikeAMap) {
  const CollisionChecker cc(wallAtY2(), wallOptions(1.0, 0.01));
  EXPECT_EQ(cc.backend().name(), "sphere world");
  EXPECT_DOUBLE_EQ(cc.clearance(Vec3(0, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(cc.clearanceExact(Vec3(0, -3, 0)), 5.0);
  EXPECT_TRUE(cc.isFree(Vec3(0, 0, 0)));
  EXPECT_EQ(cc.checkPoint(Vec3(0, 1.5, 0)).status, PointStatus::TooClose);
  EXPECT_EQ(cc.checkPoint(Vec3(0, 0, 60)).status, PointStatus::OutOfRange);
  EXPECT_TRUE(cc.checkSegment(Vec3(-20, 0, 0), Vec3(20, 0, 0)).free);
  const SegmentCheck into = cc.checkSegment(Vec3(0, -5, 0), Vec3(0, 1.5, 0));
  EXPECT_FALSE(into.free);
  EXPECT_EQ(into.reason, PointStatus::TooClose);
  EXPECT_FALSE(cc.belowSurface(Vec3(0, 0, 0)));
}

TEST(CheckerViews, InflatedKeepsTheClearancesAndRaisesS) {
  const CheckerPtr base = test::campusChecker();
  const CollisionChecker strict = base->inflated(1.0);
  EXPECT_DOUBLE_EQ(strict.safeDistance(), base->safeDistance() + 1.0);
  EXPECT_EQ(strict.cspace().min_m, base->cspace().min_m);
  EXPECT_EQ(strict.mapKind(), base->mapKind());
  EXPECT_THROW(base->inflated(-2.0 * base->safeDistance()), InvalidArgument);
  Rng rng(3);
  int tighter = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p = uniformIn(rng, base->cspace());
    const double c = base->clearance(p);
    ASSERT_EQ(strict.clearance(p), c) << formatVec(p);
    EXPECT_EQ(strict.checkPoint(p).free(), c >= strict.safeDistance());
    if (base->checkPoint(p).free() && !strict.checkPoint(p).free()) ++tighter;
    // Whatever the view certifies, the base certifies too.
    const Vec3 q = uniformIn(rng, base->cspace());
    if (strict.checkSegment(p, q).free) {
      EXPECT_TRUE(base->checkSegment(p, q).free) << formatVec(p) << formatVec(q);
    }
  }
  EXPECT_GT(tighter, 0);
  // A view counts in the checker it came from.
  base->resetCounters();
  (void)strict.clearance(Vec3(1, 2, 3));
  EXPECT_EQ(base->counters().clearance_queries, 1u);
}

TEST(CheckerViews, InflatedHonoursTheMinimumAdvanceRatio) {
  // Along y = 0 the clearance is 2: with S' = 1.25 every ball has radius 0.75, below the
  // minimum advance 1.0 * S' but far above 0.01 * S'.
  const CollisionChecker fine(wallAtY2(), wallOptions(1.0, 0.01)), coarse(wallAtY2(), wallOptions(1.0, 1.0));
  EXPECT_TRUE(fine.inflated(0.25).checkSegment(Vec3(-20, 0, 0), Vec3(20, 0, 0)).free);
  const SegmentCheck sc = coarse.inflated(0.25).checkSegment(Vec3(-20, 0, 0), Vec3(20, 0, 0));
  EXPECT_FALSE(sc.free);
  EXPECT_EQ(sc.reason, PointStatus::Uncertified);
}

TEST(CheckerViews, ShortcutsHonourTheMinimumAdvanceRatio) {
  // A detour away from the wall: the straight shortcut along y = 0 needs balls of radius 0.75
  // at S + margin = 1.25, which a minimum advance of 1.0 * 1.25 refuses.
  const Path detour{Vec3(0, 0, 0), Vec3(10, -4, 0), Vec3(20, 0, 0)};
  ShortcutOptions so;
  so.margin_m = 0.25;
  so.random_iterations = 0;
  const CollisionChecker fine(wallAtY2(), wallOptions(1.0, 0.01)), coarse(wallAtY2(), wallOptions(1.0, 1.0));
  const ShortcutResult straight = shortcutPath(detour, fine, so);
  EXPECT_NEAR(straight.length_after_m, 20.0, 1e-9);
  const ShortcutResult bent = shortcutPath(detour, coarse, so);
  EXPECT_GT(bent.length_after_m, 20.5) << "the shortcut ignored min_advance_ratio";
  const CollisionChecker strict = coarse.inflated(0.25);
  for (std::size_t i = 0; i + 1 < bent.path.size(); ++i)
    EXPECT_TRUE(strict.checkSegment(bent.path[i], bent.path[i + 1]).free ||
                coarse.checkSegment(bent.path[i], bent.path[i + 1]).free);
}

TEST(CheckerViews, CertifiedPrefixStopsBeforeTheObstacle) {
  const CollisionChecker cc(wallAtY2(), wallOptions(1.0, 0.01));
  const auto world = std::static_pointer_cast<const SphereWorld>(wallAtY2());
  // Toward the wall: free up to y = 1 (distance S), where the balls run out.
  const PrefixCheck toward = cc.certifiedPrefix(Vec3(0, -10, 0), Vec3(0, 1.9, 0));
  EXPECT_FALSE(toward.free);
  EXPECT_TRUE(toward.reason == PointStatus::TooClose || toward.reason == PointStatus::Uncertified);
  EXPECT_LE(toward.last_valid.y(), 1.0 + 1e-9);
  EXPECT_GT(toward.last_valid.y(), 0.9);
  for (double f = 0.0; f <= toward.fraction; f += 0.001)
    EXPECT_GE(world->exactDistance(Vec3(0, -10 + 11.9 * f, 0)), 1.0 - 1e-9);
  // Along the wall (balls of radius 0.5 at S = 1.5): free with the default ratio, cut short
  // after one ball by a ratio of 1.
  EXPECT_TRUE(
      CollisionChecker(wallAtY2(), wallOptions(1.5, 0.01)).certifiedPrefix(Vec3(-20, 0, 0), Vec3(20, 0, 0)).free);
  const CollisionChecker coarse(wallAtY2(), wallOptions(1.5, 1.0));
  const PrefixCheck cut = coarse.certifiedPrefix(Vec3(-20, 0, 0), Vec3(20, 0, 0));
  EXPECT_FALSE(cut.free);
  EXPECT_EQ(cut.reason, PointStatus::Uncertified);
  EXPECT_NEAR(cut.fraction, 0.5 / 40.0, 1e-12);
  EXPECT_EQ(cut.queries, 1u);
  // A start outside the C-space certifies nothing.
  const PrefixCheck out = cc.certifiedPrefix(Vec3(0, 0, 60), Vec3(0, 0, 0));
  EXPECT_EQ(out.reason, PointStatus::OutOfRange);
  EXPECT_EQ(out.fraction, 0.0);
}
