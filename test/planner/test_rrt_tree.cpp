// The RRT tree's EXTEND: its three outcomes, the nodes it adds, and the queries it counts.
#include "planner/rrt_tree.hpp"
#include "smoothing/sphere_world.hpp"

#include <gtest/gtest.h>

using namespace torrt;
using detail::ExtendStatus;
using detail::RrtTree;

namespace {

/// S = 1 in a 100 m box, a wall filling 20 <= x <= 30.
const test::SphereWorldChecker& wallWorld() {
  static const test::SphereWorldChecker world({}, 1.0, Aabb(Vec3(-50, -50, -50), Vec3(50, 50, 50)),
                                              {{Vec3(20, -50, -50), Vec3(30, 50, 50)}});
  return world;
}

}  // namespace

TEST(RrtTree, ExtendReachesANearSampleStepByStep) {
  std::uint64_t queries = 0;
  RrtTree t(wallWorld(), Vec3(0, 0, 0), queries);
  EXPECT_EQ(queries, 1u);  // the root's clearance
  const auto e = t.extend(0, Vec3(12, 0, 0), -1.0, 5, 5.0);
  EXPECT_EQ(e.status, ExtendStatus::Reached);
  ASSERT_EQ(t.size(), 4u);  // root, 5, 10, 12
  EXPECT_EQ(e.last, 3);
  EXPECT_EQ(t.node(e.last).p, Vec3(12, 0, 0));
  EXPECT_DOUBLE_EQ(t.node(e.last).clearance, 8.0);
  const Path branch = t.branch(e.last);
  ASSERT_EQ(branch.size(), 4u);
  EXPECT_EQ(branch.front(), Vec3(0, 0, 0));
  EXPECT_NEAR((branch[1] - Vec3(5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_GT(queries, 1u);
  // Already there: reached without a new node.
  const auto again = t.extend(e.last, Vec3(12, 0, 0), -1.0, 5, 5.0);
  EXPECT_EQ(again.status, ExtendStatus::Reached);
  EXPECT_EQ(again.last, -1);
  EXPECT_EQ(t.size(), 4u);
}

TEST(RrtTree, ExtendAdvancesUntilTheStepsOrTheWayRunOut) {
  std::uint64_t queries = 0;
  RrtTree t(wallWorld(), Vec3(0, 0, 0), queries);
  const auto one = t.extend(0, Vec3(0, 40, 0), -1.0, 1, 5.0);
  EXPECT_EQ(one.status, ExtendStatus::Advanced);
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.node(one.last).parent, 0);
  // Toward the wall: steps up to x = 15 are free, the one to x = 20 is not (S = 1).
  const auto wall = t.extend(0, Vec3(40, 0, 0), -1.0, 50, 5.0);
  EXPECT_EQ(wall.status, ExtendStatus::Advanced);
  EXPECT_NEAR(t.node(wall.last).p.x(), 15.0, 1e-9);
  // From there the first step is blocked: trapped, nothing added.
  const std::size_t before = t.size();
  const auto trapped = t.extend(wall.last, Vec3(40, 0, 0), -1.0, 50, 5.0);
  EXPECT_EQ(trapped.status, ExtendStatus::Trapped);
  EXPECT_EQ(trapped.last, -1);
  EXPECT_EQ(t.size(), before);
}

TEST(RrtTree, ConnectsChecksTheEdgeAndCountsItsQueries) {
  std::uint64_t queries = 0;
  RrtTree t(wallWorld(), Vec3(0, 0, 0), queries);
  RrtTree other(wallWorld(), Vec3(0, 45, 0), queries);  // beyond the two end balls: a query between
  RrtTree beyond(wallWorld(), Vec3(40, 0, 0), queries);
  EXPECT_EQ(queries, 3u);
  EXPECT_TRUE(t.connects(0, other.root()));
  const std::uint64_t after_free = queries;
  EXPECT_GT(after_free, 3u);
  EXPECT_FALSE(t.connects(0, beyond.root()));
  EXPECT_GT(queries, after_free);
}
