// Real map: RRT paths on AHN3 Delft, smoothed by every smoother, must be collision-free against
// the raw cloud by brute force (test/support/oracle.hpp), not only by the checker's certificate.
#include "support/data.hpp"
#include "support/oracle.hpp"

#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/planner/grid_search.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace torrt {
namespace {

TEST(SmoothingRealMap, Ahn3TrajectoriesAreCollisionFreeByBruteForce) {
  TORRT_REQUIRE_REAL_MAPS();
  const MapPtr map = test::realMap("ahn3_delft_merged.ply");
  ASSERT_TRUE(map);
  const double s = 3.0;
  AnalysisOptions ao;
  ao.safe_distance_m = s;
  ao.step_size_m = 5.0;
  const MapAnalysis an = analyzeMap(*map, ao);
  CheckerOptions co;
  co.safe_distance_m = s;
  co.map_kind = MapKind::Airborne;
  co.cspace = an.cspace;
  // Low altitude (ceiling 14 m above the ground, as in bench_planning): paths must wind between
  // roofs and trees, so every smoother has corners to cut.
  co.cspace.max_m.z() = map->bounds().min_m.z() + 14.0;
  const CheckerPtr checker = makeKdTreeChecker(map, co);
  const auto queries = feasibleQueries(*checker, 2, 100.0, 2.5, 42);
  ASSERT_FALSE(queries.empty());
  for (const auto& q : queries) {
    RrtOptions ro;
    ro.step_size_m = 5.0;
    ro.seed = 1;
    ro.max_time_s = 600.0;  // bounded by the iterations (10^6), not by the (loaded) machine's clock
    TargetRrt rrt(checker, ro);
    const PlanResult plan = rrt.solve(q.start, q.goal);
    ASSERT_TRUE(plan.solved()) << plan.message;
    // kind None is the RRT polyline itself (its segments are the collision module's business).
    for (SmootherKind kind : {SmootherKind::Shortcut, SmootherKind::BSpline, SmootherKind::MinSnap}) {
      SmoothingOptions opt;
      opt.kind = kind;
      const SmoothingResult r = smoothPath(plan.path, *checker, opt);
      ASSERT_EQ(r.status, SmoothingStatus::Ok) << toString(kind) << ": " << r.message;
      ASSERT_TRUE(r.certified);
      for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
        EXPECT_TRUE(checker->checkSegment(r.waypoints[i], r.waypoints[i + 1]).free) << "edge " << i;
      std::printf(
          "[ahn3] %-8s rrt %zu wp %.1f m -> %zu wp %.1f m, %.1f s, vmax %.2f amax %.2f, repairs %d, "
          "iterations %d, min clearance %.2f m, %.2f ms\n",
          toString(kind).c_str(), plan.path.size(), r.length_before_m, r.waypoints.size(), r.length_after_m,
          r.duration_s, r.max_speed_mps, r.max_accel_mps2, r.repairs, r.solver_iterations, r.min_clearance_m,
          r.smoothing_time_s * 1e3);
      EXPECT_LE(r.max_speed_mps, opt.limits.max_speed_mps * (1 + 1e-6));
      EXPECT_LE(r.max_accel_mps2, opt.limits.max_accel_mps2 * (1 + 1e-6));
      Path samples;
      for (const auto& smp : r.trajectory.sample(0.02)) samples.push_back(smp.p_w_m);
      const double truth = test::bruteMinClearance(map->points(), MapKind::Airborne, samples, 0.1, s + 1.0);
      EXPECT_GE(truth, s - 1e-6) << toString(kind) << " comes within " << truth << " m of the cloud";
      for (const auto& smp : r.trajectory.sample(0.5)) ASSERT_TRUE(checker->cspace().contains(smp.p_w_m));
    }
  }
}

}  // namespace
}  // namespace torrt
