// The OMPL adaptor: the certified validity checker and motion validator agree with the torrt
// checker, their lastValid prefix is really free, and an RRTConnect plan through the adaptor is
// collision-free by brute force. The "as users do" set-up is exercised for counting.
#include "smoothing/sphere_world.hpp"
#include "support/oracle.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/map/scene_generator.hpp"
#include "torrt/ompl/adaptor.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

using namespace torrt;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's seed is process-global and must be set before any OMPL RNG exists.
const bool kOmplSeeded = [] {
  ompl::RNG::setSeed(12345);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return true;
}();

using test::campusChecker;

}  // namespace

TEST(OmplAdaptor, StateSpaceHasTheCspaceBounds) {
  ASSERT_TRUE(kOmplSeeded);
  auto cc = campusChecker();
  auto setup = omplx::setupCertified(cc);
  const auto& b = setup.si->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  for (unsigned i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(b.low[i], cc->cspace().min_m[static_cast<int>(i)]);
    EXPECT_DOUBLE_EQ(b.high[i], cc->cspace().max_m[static_cast<int>(i)]);
  }
  EXPECT_THROW(omplx::makeStateSpace(Aabb{}), InvalidArgument);
  EXPECT_THROW(omplx::setupAsUsersDo(test::campusMap(), cc->cspace(), 3.0, 0.0), InvalidArgument);
}

TEST(OmplAdaptor, ValidityAndMotionAgreeWithTheChecker) {
  auto cc = campusChecker();
  auto setup = omplx::setupCertified(cc);
  const auto& si = setup.si;
  ob::ScopedState<> a(si), b(si);
  Rng rng(7);
  int valid = 0, motions_free = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p = uniformIn(rng, cc->cspace());
    omplx::fromVec3(p, a.get());
    const bool v = si->isValid(a.get());
    EXPECT_EQ(v, cc->checkPoint(p).free()) << formatVec(p);
    valid += v;
    double dist = 0;
    EXPECT_EQ(si->getStateValidityChecker()->isValid(a.get(), dist), v);
    EXPECT_NEAR(dist, cc->clearance(p) - cc->safeDistance(), 1e-9);
    // Segments of up to 60 m from p.
    const Vec3 q = p + (uniformIn(rng, Aabb(Vec3::Constant(-30), Vec3::Constant(30))));
    if (!cc->cspace().contains(q)) continue;
    omplx::fromVec3(q, b.get());
    const bool m = si->checkMotion(a.get(), b.get());
    EXPECT_EQ(m, cc->checkSegment(p, q).free) << formatVec(p) << " -> " << formatVec(q);
    motions_free += m;
  }
  EXPECT_GT(valid, 50);
  EXPECT_GT(motions_free, 20);
  EXPECT_GT(setup.counts->state_checks.load(), 0u);
  EXPECT_GT(setup.counts->motion_checks.load(), 0u);
  EXPECT_GT(setup.counts->distance_queries.load(), setup.counts->motion_checks.load());
}

TEST(OmplAdaptor, LastValidPrefixIsFreeByBruteForce) {
  auto cc = campusChecker();
  auto map = test::campusMap();
  auto setup = omplx::setupCertified(cc);
  const auto& si = setup.si;
  ob::ScopedState<> a(si), b(si), last(si);
  Rng rng(11);
  int blocked = 0;
  for (int i = 0; i < 300 && blocked < 25; ++i) {
    const Vec3 p = uniformIn(rng, cc->cspace());
    if (!cc->checkPoint(p).free()) continue;
    const Vec3 q = uniformIn(rng, cc->cspace());
    omplx::fromVec3(p, a.get());
    omplx::fromVec3(q, b.get());
    std::pair<ob::State*, double> lv(last.get(), -1.0);
    const bool m = si->checkMotion(a.get(), b.get(), lv);
    if (m) {
      EXPECT_TRUE(cc->checkSegment(p, q).free);
      continue;
    }
    ++blocked;
    ASSERT_GE(lv.second, 0.0);
    ASSERT_LT(lv.second, 1.0);
    const Vec3 l = omplx::toVec3(last.get());
    EXPECT_LT((l - (p + (q - p) * lv.second)).norm(), 1e-6);
    const double brute = test::bruteMinClearance(map->points(), cc->mapKind(), {p, l}, 0.05, cc->safeDistance() + 1.0);
    EXPECT_GE(brute, cc->safeDistance() - 1e-6) << formatVec(p) << " -> " << formatVec(l);
  }
  EXPECT_GE(blocked, 10);
}

TEST(OmplAdaptor, LastValidHonoursTheMinimumAdvanceRatio) {
  // A wall filling y >= 2: along y = 0 every ball has radius 2 - S = 0.5, below the minimum
  // advance 1.0 * S but far above the default 0.01 * S.
  auto wall = std::make_shared<const test::SphereWorld>(
      std::vector<test::Ball>{}, std::vector<test::Block>{{Vec3(-100, 2, -100), Vec3(100, 10, 100)}});
  auto lastValidAlongTheWall = [&](double ratio, double& fraction) {
    CheckerOptions o = test::sphereWorldOptions(1.5, Aabb(Vec3(-50, -50, -50), Vec3(50, 1.99, 50)));
    o.min_advance_ratio = ratio;
    auto setup = omplx::setupCertified(std::make_shared<const CollisionChecker>(wall, o));
    ob::ScopedState<> a(setup.si), b(setup.si), last(setup.si);
    omplx::fromVec3(Vec3(-20, 0, 0), a.get());
    omplx::fromVec3(Vec3(20, 0, 0), b.get());
    std::pair<ob::State*, double> lv(last.get(), -1.0);
    const bool free = setup.si->checkMotion(a.get(), b.get(), lv);
    fraction = lv.second;
    return free;
  };
  double fraction = -1.0;
  EXPECT_TRUE(lastValidAlongTheWall(0.01, fraction));
  EXPECT_FALSE(lastValidAlongTheWall(1.0, fraction)) << "lastValid ignored min_advance_ratio";
  EXPECT_NEAR(fraction, 0.5 / 40.0, 1e-12);
}

TEST(OmplAdaptor, RrtConnectThroughTheAdaptorIsCollisionFree) {
  auto cc = campusChecker();
  auto map = test::campusMap();
  int solved = 0;
  for (const auto& q : campusPresets()) {
    auto setup = omplx::setupCertified(cc);
    auto pdef = std::make_shared<ob::ProblemDefinition>(setup.si);
    ob::ScopedState<> s(setup.si), g(setup.si);
    omplx::fromVec3(q.start, s.get());
    omplx::fromVec3(q.goal, g.get());
    pdef->setStartAndGoalStates(s, g);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(setup.si));
    auto planner = std::make_shared<og::RRTConnect>(setup.si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus st = planner->solve(ob::timedPlannerTerminationCondition(10.0));
    ASSERT_EQ(st, ob::PlannerStatus::EXACT_SOLUTION) << "preset " << q.id;
    ++solved;
    const Path path = omplx::toPath(*pdef->getSolutionPath()->as<og::PathGeometric>());
    ASSERT_GE(path.size(), 2u);
    EXPECT_LT((path.front() - q.start).norm(), 1e-9);
    EXPECT_LT((path.back() - q.goal).norm(), 1e-9);
    EXPECT_EQ(firstUncertifiedEdge(*cc, path), -1);
    const double brute = test::bruteMinClearance(map->points(), cc->mapKind(), path, 0.1, cc->safeDistance() + 1.0);
    EXPECT_GE(brute, cc->safeDistance() - 1e-6) << "preset " << q.id << ": the OMPL path comes too close (brute force)";
  }
  EXPECT_EQ(solved, 3);
}

TEST(OmplAdaptor, AsUsersDoCountsNearestPointQueries) {
  auto cc = campusChecker();
  auto map = test::campusMap();
  auto setup = omplx::setupAsUsersDo(map, cc->cspace(), cc->safeDistance());
  ob::ScopedState<> a(setup.si);
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = uniformIn(rng, cc->cspace());
    omplx::fromVec3(p, a.get());
    EXPECT_EQ(setup.si->isValid(a.get()), map->nearestDistance(p) >= cc->safeDistance());
  }
  EXPECT_EQ(setup.counts->state_checks.load(), 100u);
  EXPECT_EQ(setup.counts->distance_queries.load(), 100u);
  // The discrete resolution is a fraction of the largest extent.
  EXPECT_NEAR(setup.si->getStateValidityCheckingResolution(), 0.01, 1e-12);
}

TEST(OmplAdaptor, AsUsersDoCallsTheInsideOfBuildingsFree) {
  // The key finding of the benchmark in one deterministic check: the nearest-point rule accepts
  // states under a sampled roof (far from every point, inside a building), which the airborne
  // certified checker rejects as BelowSurface.
  auto cc = campusChecker();
  auto map = test::campusMap();
  auto users = omplx::setupAsUsersDo(map, cc->cspace(), cc->safeDistance());
  auto ours = omplx::setupCertified(cc);
  ob::ScopedState<> a(users.si);
  Rng rng(21);
  int found = 0;
  for (int i = 0; i < 20000 && found < 5; ++i) {
    const Vec3 p = uniformIn(rng, cc->cspace());
    if (!cc->belowSurface(p) || map->nearestDistance(p) < cc->safeDistance()) continue;
    omplx::fromVec3(p, a.get());
    EXPECT_TRUE(users.si->isValid(a.get())) << formatVec(p);
    EXPECT_FALSE(ours.si->isValid(a.get())) << formatVec(p);
    EXPECT_EQ(cc->checkPoint(p).status, PointStatus::BelowSurface);
    ++found;
  }
  EXPECT_EQ(found, 5) << "no state inside a building far from every point: the campus map changed?";
}
