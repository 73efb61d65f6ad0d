// The target-oriented RRT: statistical success over fixed seeds, every path re-checked by brute
// force, determinism, statuses; and the real-map regression (AHN3 Delft, Toronto).
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/error.hpp"
#include "torrt/map/scene_generator.hpp"
#include "torrt/planner/grid_search.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/smoothing/anytime.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace torrt;

namespace {

using test::campusChecker;

void expectSafe(const MapPtr& map, const CollisionChecker& cc, const PlanResult& r, const Vec3& s, const Vec3& g) {
  ASSERT_TRUE(r.solved()) << toString(r.status) << ": " << r.message;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), s);
  EXPECT_EQ(r.path.back(), g);
  for (const auto& p : r.path) EXPECT_TRUE(cc.cspace().contains(p));
  // A certified lower bound of the exact brute-force minimum (not a sampled minimum, which can
  // overstate it by half its spacing): it is >= S - 1e-6 iff the path keeps S to within 1e-6.
  const test::ClearanceBracket brute = test::bruteClearanceBracket(map->points(), cc.mapKind(), r.path,
                                                                   cc.safeDistance(), 1e-6, cc.safeDistance() + 1.0);
  EXPECT_GE(brute.lower, cc.safeDistance() - 1e-6)
      << "path comes too close to the map (brute force; closest sample " << brute.upper << ")";
  EXPECT_NEAR(r.length_m, pathLength(r.path), 1e-9);
  // torrt_plan and torrt_bench re-certify every edge from scratch, in path order: a planner
  // edge (checked from the tree's side, with stored clearances) must pass that check too.
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
    EXPECT_TRUE(cc.checkSegment(r.path[i], r.path[i + 1]).free) << "edge " << i << " fails re-certification";
    EXPECT_TRUE(cc.checkSegment(r.path[i + 1], r.path[i]).free) << "edge " << i << " fails reversed";
  }
}

}  // namespace

TEST(Planner, PresetsSolvedOverSeedsAndSafe) {
  auto cc = campusChecker();
  int solved = 0, total = 0;
  for (const auto& q : campusPresets()) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      RrtOptions o;
      o.max_time_s = 300;  // outcomes must not depend on machine load
      o.step_size_m = 5.0;
      o.seed = seed;
      o.max_iterations = 200000;
      TargetRrt rrt(cc, o);
      const PlanResult r = rrt.solve(q.start, q.goal);
      ++total;
      if (!r.solved()) continue;
      ++solved;
      EXPECT_EQ(r.seed, seed);
      expectSafe(test::campusMap(), *cc, r, q.start, q.goal);
    }
  }
  EXPECT_EQ(solved, total) << "success rate over 30 fixed seeds";
}

TEST(Planner, BidirectionalSolvesAndIsSafe) {
  auto cc = campusChecker();
  for (const auto& q : campusPresets()) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RrtOptions o;
      o.max_time_s = 300;  // outcomes must not depend on machine load
      o.bidirectional = true;
      o.seed = seed;
      const PlanResult r = TargetRrt(cc, o).solve(q.start, q.goal);
      expectSafe(test::campusMap(), *cc, r, q.start, q.goal);
      for (std::size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_GT((r.path[i + 1] - r.path[i]).norm(), 0.0);
    }
  }
}

TEST(Planner, RandomStepsChangeTheTreeNotTheSafety) {
  // The extension toward a random sample: one StepSize (the paper's STEER) or greedy (CONNECT),
  // with one tree or two; auto picks 1 and greedy_steps.
  RrtOptions d;
  EXPECT_EQ(d.randomSteps(MapKind::Airborne), 1);
  d.bidirectional = true;
  EXPECT_EQ(d.randomSteps(MapKind::Airborne), d.greedy_steps);
  EXPECT_EQ(d.randomSteps(MapKind::Full3d), 1);
  // With the same seed, greedy steps must grow another tree, and every path stays safe.
  auto cc = campusChecker();
  for (const auto& q : campusPresets()) {
    for (bool bi : {false, true}) {
      int differing = 0;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        PlanResult r[2];
        for (int k = 0; k < 2; ++k) {
          RrtOptions o;
          o.max_time_s = 300;  // outcomes must not depend on machine load
          o.bidirectional = bi;
          o.random_steps = k == 0 ? 1 : 50;
          o.seed = seed;
          r[k] = TargetRrt(cc, o).solve(q.start, q.goal);
          expectSafe(test::campusMap(), *cc, r[k], q.start, q.goal);
        }
        if (r[0].tree_size != r[1].tree_size || r[0].path != r[1].path) ++differing;
      }
      EXPECT_GT(differing, 0) << "random_steps 50 grew the same trees as 1";
    }
  }
}

TEST(Planner, PlainUniformSamplingStillSolvesAndIsSafe) {
  // free_space_tries = 0: every random sample uniform in the box, as in the paper.
  auto cc = campusChecker();
  for (const auto& q : campusPresets()) {
    for (bool bi : {false, true}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        RrtOptions o;
        o.max_time_s = 300;  // outcomes must not depend on machine load
        o.free_space_tries = 0;
        o.bidirectional = bi;
        o.seed = seed;
        const PlanResult r = TargetRrt(cc, o).solve(q.start, q.goal);
        ASSERT_TRUE(r.solved()) << r.message;
        expectSafe(test::campusMap(), *cc, r, q.start, q.goal);
      }
    }
  }
}

TEST(Planner, GoalBiasComparisonAllSolve) {
  // The paper's figures compare p_g = 0, 0.1, 0.5; all must solve preset 1.
  auto cc = campusChecker();
  const auto& q = campusPresets()[0];
  for (double pg : {0.0, 0.1, 0.5}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RrtOptions o;
      o.max_time_s = 300;  // iterations bound the work: a loaded machine must not change the outcome
      o.goal_bias = pg;
      o.seed = seed;
      o.max_iterations = 200000;
      const PlanResult r = TargetRrt(cc, o).solve(q.start, q.goal);
      EXPECT_TRUE(r.solved()) << "p_g " << pg << " seed " << seed;
    }
  }
}

TEST(Planner, AutoBringsInTheGoalTreeAtAnIterationCountAndStaysDeterministic) {
  auto cc = campusChecker();
  const auto& q = campusPresets()[2];
  RrtOptions o;
  o.max_time_s = 300;     // outcomes must not depend on machine load
  o.goal_tree_after = 3;  // small enough that the one tree has not reached the goal yet
  int joined = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    o.seed = seed;
    const PlanResult a = TargetRrt(cc, o).solve(q.start, q.goal);
    const PlanResult b = TargetRrt(cc, o).solve(q.start, q.goal);
    expectSafe(test::campusMap(), *cc, a, q.start, q.goal);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.goal_tree_from_iteration, b.goal_tree_from_iteration);
    if (a.goal_tree_from_iteration > 0) {
      ++joined;
      EXPECT_EQ(a.goal_tree_from_iteration, o.goal_tree_after + 1);
      EXPECT_GT(a.iterations, o.goal_tree_after);
    } else {
      EXPECT_LE(a.iterations, o.goal_tree_after);
    }
  }
  EXPECT_GT(joined, 0) << "preset 3 needs more than 3 iterations for some seed";
  // One tree to the end never brings it in; bidirectional has it from the first iteration.
  const PlanResult one = TargetRrt(cc, withAlgorithm(o, RrtAlgorithm::OneTree)).solve(q.start, q.goal);
  EXPECT_EQ(one.goal_tree_from_iteration, 0u);
  const PlanResult bi = TargetRrt(cc, withAlgorithm(o, RrtAlgorithm::Bidirectional)).solve(q.start, q.goal);
  EXPECT_EQ(bi.goal_tree_from_iteration, 1u);
}

TEST(Planner, AlgorithmVariantsSetTheirFields) {
  RrtOptions base;
  base.seed = 9;
  base.goal_bias = 0.3;
  const RrtOptions paper = withAlgorithm(base, RrtAlgorithm::Paper);
  EXPECT_FALSE(paper.bidirectional);
  EXPECT_EQ(paper.goal_tree_after, 0u);
  EXPECT_EQ(paper.free_space_tries, 0);
  EXPECT_EQ(paper.greedy_steps, 1);
  EXPECT_EQ(paper.random_steps, 1);
  EXPECT_EQ(paper.seed, 9u);
  EXPECT_EQ(paper.goal_bias, 0.3);
  EXPECT_EQ(withAlgorithm(base, RrtAlgorithm::Auto).goal_tree_after, kAutoGoalTreeAfter);
  EXPECT_TRUE(withAlgorithm(base, RrtAlgorithm::Bidirectional).bidirectional);
  for (RrtAlgorithm a : {RrtAlgorithm::Auto, RrtAlgorithm::OneTree, RrtAlgorithm::Bidirectional, RrtAlgorithm::Paper})
    EXPECT_EQ(parseRrtAlgorithm(toString(a), "--algorithm"), a);
  EXPECT_THROW(parseRrtAlgorithm("fast", "--algorithm"), InvalidArgument);
  auto cc = campusChecker();
  for (const auto& q : campusPresets()) {
    RrtOptions o = paper;
    o.max_time_s = 300;
    const PlanResult r = TargetRrt(cc, o).solve(q.start, q.goal);
    expectSafe(test::campusMap(), *cc, r, q.start, q.goal);
  }
}

TEST(Planner, AnytimeShorteningKeepsTheShortestCertifiedPath) {
  auto cc = campusChecker();
  for (const auto& q : campusPresets()) {
    RrtOptions o = withAlgorithm({}, RrtAlgorithm::Auto);
    o.max_time_s = 300;  // outcomes must not depend on machine load
    const PlanResult first = TargetRrt(cc, o).solve(q.start, q.goal);
    ASSERT_TRUE(first.solved());
    AnytimeOptions ao;
    ao.time_s = 300;
    ao.max_rounds = 4;  // the round cap ends the run: deterministic
    const AnytimeResult a = shortenAnytime(cc, o, first, ao), b = shortenAnytime(cc, o, first, ao);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.rounds, 4u);
    EXPECT_NEAR(a.first_length_m, first.length_m, 1e-9);
    EXPECT_LE(a.final_length_m, a.first_length_m + 1e-9);
    EXPECT_NEAR(a.final_length_m, pathLength(a.path), 1e-9);
    EXPECT_GE(a.final_length_m, (q.goal - q.start).norm() - 1e-9);
    PlanResult as_plan = first;
    as_plan.path = a.path;
    as_plan.length_m = a.final_length_m;
    expectSafe(test::campusMap(), *cc, as_plan, q.start, q.goal);  // brute force over every point
  }
  AnytimeOptions bad;
  bad.time_s = 0;
  EXPECT_THROW(bad.validate(), InvalidArgument);
}

TEST(Planner, SameSeedSamePath) {
  auto cc = campusChecker();
  const auto& q = campusPresets()[1];
  RrtOptions o;
  o.max_time_s = 300;  // outcomes must not depend on machine load
  o.seed = 77;
  const PlanResult a = TargetRrt(cc, o).solve(q.start, q.goal);
  const PlanResult b = TargetRrt(cc, o).solve(q.start, q.goal);
  ASSERT_TRUE(a.solved());
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.iterations, b.iterations);
  o.seed = 78;
  const PlanResult c = TargetRrt(cc, o).solve(q.start, q.goal);
  EXPECT_NE(a.path, c.path);
}

TEST(Planner, InvalidEndpointsAreStatusesThatSayWhy) {
  auto cc = campusChecker();
  const Vec3 free_p = campusPresets()[0].start;
  RrtOptions o;
  o.max_time_s = 300;  // outcomes must not depend on machine load
  TargetRrt rrt(cc, o);
  PlanResult r = rrt.solve(Vec3(-50, 0, 20), free_p);
  EXPECT_EQ(r.status, PlanStatus::InvalidStart);
  EXPECT_NE(r.message.find("outside the C-space"), std::string::npos) << r.message;
  r = rrt.solve(free_p, Vec3(190, 80, 20));  // inside building 1
  EXPECT_EQ(r.status, PlanStatus::InvalidGoal);
  EXPECT_NE(r.message.find("under the sampled surface"), std::string::npos) << r.message;
  r = rrt.solve(free_p, Vec3(175, 65, 41.5));  // just above its roof
  EXPECT_EQ(r.status, PlanStatus::InvalidGoal);
  EXPECT_NE(r.message.find("clearance"), std::string::npos) << r.message;
}

TEST(Planner, UnreachableGoalTimesOutWithinBudget) {
  // A goal enclosed by a closed box of points (full3d): free, but unreachable.
  std::vector<Vec3f> pts;
  for (float a = -10; a <= 10; a += 0.5f)
    for (float b = -10; b <= 10; b += 0.5f) {
      for (float c : {-10.0f, 10.0f}) {
        pts.emplace_back(a, b, c);
        pts.emplace_back(a, c, b);
        pts.emplace_back(c, a, b);
      }
    }
  auto map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "box");
  CheckerOptions co;
  co.safe_distance_m = 1.0;
  co.map_kind = MapKind::Full3d;
  co.cspace = Aabb(Vec3(-30, -30, -30), Vec3(30, 30, 30));
  auto cc = makeKdTreeChecker(map, co);
  RrtOptions o;
  o.step_size_m = 2.0;
  // The time budget ends the plan, whatever the machine's speed: the iterations cannot (10^12),
  // and the plan reports the budget it ran to. How long past it the plan stops depends on the
  // machine's load, so no upper bound on the time is asserted; the iterations show it stopped.
  o.max_time_s = 0.2;
  o.max_iterations = 1000000000000ULL;
  const PlanResult r = TargetRrt(cc, o).solve(Vec3(-25, -25, -25), Vec3(0, 0, 0));
  EXPECT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_GE(r.planning_time_s, 0.2);
  EXPECT_LT(r.iterations, o.max_iterations);
  o.max_iterations = 100;
  EXPECT_EQ(TargetRrt(cc, o).solve(Vec3(-25, -25, -25), Vec3(0, 0, 0)).status, PlanStatus::IterationLimit);
  int calls = 0;
  o.max_iterations = 1000000;
  EXPECT_EQ(TargetRrt(cc, o).solve(Vec3(-25, -25, -25), Vec3(0, 0, 0), [&] { return ++calls > 3; }).status,
            PlanStatus::Stopped);
}

TEST(Planner, BadOptionsThrow) {
  auto cc = campusChecker();
  RrtOptions o;
  o.max_time_s = 300;  // outcomes must not depend on machine load
  o.goal_bias = 1.5;
  EXPECT_THROW(TargetRrt(cc, o), InvalidArgument);
  o = RrtOptions{};
  o.step_size_m = 0;
  EXPECT_THROW(TargetRrt(cc, o), InvalidArgument);
  o = RrtOptions{};
  o.random_steps = -1;
  EXPECT_THROW(TargetRrt(cc, o), InvalidArgument);
  o = RrtOptions{};
  o.free_space_tries = -1;
  try {
    TargetRrt(cc, o);
    FAIL() << "free_space_tries = -1 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("free_space_tries"), std::string::npos) << e.what();
  }
}

TEST(Planner, GridSearchProvesFeasibility) {
  auto cc = campusChecker();
  const auto& q = campusPresets()[2];
  const GridSearchResult g = gridSearch(*cc, q.start, q.goal, 2.5);
  ASSERT_TRUE(g.found);
  for (std::size_t i = 0; i + 1 < g.path.size(); ++i) EXPECT_TRUE(cc->checkSegment(g.path[i], g.path[i + 1]).free);
}

// ---- real-map regression: >= 20 fixed pairs per map, open and low altitude, all solved, all
// verified by brute force (never under the surface: the oracle uses the airborne column rule).
namespace {
void realMapRegression(const char* file) {
  auto map = test::realMap(file);
  ASSERT_TRUE(map);
  AnalysisOptions ao;
  ao.step_size_m = 5.0;
  ao.safe_distance_m = 3.0;
  const MapAnalysis an = analyzeMap(*map, ao);
  ASSERT_TRUE(an.ok) << an.failure;
  for (const bool low : {false, true})
    for (const bool bi : {false, true}) {
      CheckerOptions co;
      co.safe_distance_m = 3.0;
      co.cspace = an.cspace;
      if (low) co.cspace.max_m.z() = map->bounds().min_m.z() + 14.0;  // a low ceiling: weave between buildings
      auto cc = makeKdTreeChecker(map, co);
      const auto queries = feasibleQueries(*cc, 12, 100.0, 2.5, low ? 1001 : 1000);
      ASSERT_EQ(queries.size(), 12u);
      int i = 0;
      for (const auto& q : queries) {
        RrtOptions o;
        o.step_size_m = 5.0;
        o.seed = static_cast<std::uint64_t>(++i);
        o.max_time_s = 300;  // bounded by iterations, not by the (loaded) machine's speed
        o.max_iterations = 300000;
        o.bidirectional = bi;
        const PlanResult r = TargetRrt(cc, o).solve(q.start, q.goal);
        SCOPED_TRACE(std::string(file) + (low ? " low" : " open") + (bi ? " bidirectional" : "") + " query " +
                     std::to_string(i));
        expectSafe(map, *cc, r, q.start, q.goal);
        for (const auto& p : r.path) EXPECT_FALSE(cc->belowSurface(p));
      }
    }
}
}  // namespace

TEST(PlannerRealMaps, Ahn3Delft24Pairs) {
  TORRT_REQUIRE_REAL_MAPS();
  realMapRegression("ahn3_delft_merged.ply");
}

TEST(PlannerRealMaps, Toronto24Pairs) {
  TORRT_REQUIRE_REAL_MAPS();
  realMapRegression("TO_core_last_zoom.ply");
}

TEST(PlannerThreads, SharedMapAndCheckerAcrossThreads) {
  // Several planners on several threads share one map and one checker: every result equals the
  // single-threaded one for its seed (queries are const and thread-safe; counters are atomic).
  auto cc = campusChecker();
  const auto& q = campusPresets()[1];
  constexpr int kThreads = 4;
  std::vector<PlanResult> serial(kThreads), parallel(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    RrtOptions o;
    o.max_time_s = 300;  // outcomes must not depend on machine load
    o.seed = 100 + static_cast<std::uint64_t>(i);
    serial[static_cast<std::size_t>(i)] = TargetRrt(cc, o).solve(q.start, q.goal);
  }
  cc->resetCounters();
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      RrtOptions o;
      o.max_time_s = 300;  // outcomes must not depend on machine load
      o.seed = 100 + static_cast<std::uint64_t>(i);
      parallel[static_cast<std::size_t>(i)] = TargetRrt(cc, o).solve(q.start, q.goal);
    });
  for (auto& t : threads) t.join();
  std::uint64_t total = 0;
  for (int i = 0; i < kThreads; ++i) {
    const auto& a = serial[static_cast<std::size_t>(i)];
    const auto& b = parallel[static_cast<std::size_t>(i)];
    ASSERT_TRUE(b.solved());
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.collision_queries, b.collision_queries);
    total += b.collision_queries;
  }
  // Each solve counts its own queries; the shared atomic counter saw all of them and nothing
  // else (it was reset before the threads started), so the two agree exactly.
  EXPECT_EQ(cc->counters().clearance_queries, total);
}
