// The smoothing pipeline on analytic worlds: every kind is certified, collision-free by an exact
// oracle, within the limits; corner cuts are repaired; failures are statuses, never unsafe output.
#include "sphere_world.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/smoothing/shortcut.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/io/report_json.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace torrt {
namespace {

using test::Ball;
using test::SphereWorldChecker;

// An L-shaped detour around a big ball: the straight line start-goal is blocked, so the shortcut
// path hugs the ball and a smooth curve is tempted to cut into its safety shell.
SphereWorldChecker cornerWorld() {
  return SphereWorldChecker({{Vec3(25, 25, 10), 12.0}}, 2.0, Aabb(Vec3(-10, -10, 0), Vec3(60, 60, 30)));
}
const Path kCornerPath{Vec3(0, 0, 10), Vec3(20, 0, 10), Vec3(40, 0, 10), Vec3(40, 20, 10), Vec3(40, 40, 10)};

// A field of balls and a zig-zag path between them (like an RRT path: detours and jitter).
std::vector<Ball> forestBalls() {
  std::vector<Ball> balls;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      balls.push_back({Vec3(10.0 + 15.0 * i, 10.0 + 15.0 * j, 10.0 + 3.0 * ((i + j) % 3)), 4.0});
  return balls;
}
SphereWorldChecker forestWorld() {
  return SphereWorldChecker(forestBalls(), 1.5, Aabb(Vec3(0, 0, 0), Vec3(100, 100, 30)));
}

// Oracle independent of the checker and of any sampling: the exact distance of segment a-b from
// the nearest ball (closest point of the segment to each centre, less the radius).
double exactSegmentClearance(const std::vector<Ball>& balls, const Vec3& a, const Vec3& b) {
  double best = std::numeric_limits<double>::infinity();
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  for (const Ball& ball : balls) {
    const double t = len2 > 0 ? std::clamp((ball.center - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::max(0.0, (a + t * ab - ball.center).norm() - ball.radius_m));
  }
  return best;
}
Path forestPath() {
  // Along the free lanes y = 17.5 and x = 92.5 with jitter, as a goal-biased RRT would leave it.
  Path p;
  Rng rng(3);
  for (int k = 0; k <= 18; ++k)
    p.push_back(Vec3(2.0 + 5.0 * k, 17.5 + rng.uniform(-1.5, 1.5), 12.0 + rng.uniform(-1, 1)));
  p.push_back(Vec3(92.5, 20.0, 12.0));
  for (int k = 1; k <= 14; ++k)
    p.push_back(Vec3(92.5 + rng.uniform(-1.5, 1.5), 20.0 + 5.0 * k, 12.0 + rng.uniform(-1, 1)));
  return p;
}

// Oracle: dense samples of the returned trajectory against the exact analytic distance.
double sampledMinDistance(const Trajectory& traj, const SphereWorldChecker& world, double dt = 0.002) {
  double best = 1e9;
  for (const auto& s : traj.sample(dt)) best = std::min(best, world.exactDistance(s.p_w_m));
  return best;
}

void expectSafeAndWithinLimits(const SmoothingResult& r, const SphereWorldChecker& world, const SmoothingOptions& opt,
                               const Path& input) {
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_TRUE(r.certified);
  // Every edge of the returned waypoint path passes a plain checkSegment (the CLI re-checks so).
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    EXPECT_TRUE(world.checkSegment(r.waypoints[i], r.waypoints[i + 1]).free) << "edge " << i;
  EXPECT_GE(sampledMinDistance(r.trajectory, world), world.safeDistance() - 1e-9);
  EXPECT_LT((r.trajectory.evaluate(0.0) - input.front()).norm(), 1e-9);
  EXPECT_LT((r.trajectory.evaluate(r.trajectory.duration()) - input.back()).norm(), 1e-6);
  EXPECT_LT(r.trajectory.evaluate(0.0, 1).norm(), 1e-9);
  EXPECT_LT(r.trajectory.evaluate(r.trajectory.duration(), 1).norm(), 1e-6);
  double vmax = 0.0, amax = 0.0, vz = 0.0, az = 0.0;
  for (const auto& s : r.trajectory.sample(0.005)) {
    vmax = std::max(vmax, s.v_w_mps.norm());
    amax = std::max(amax, s.a_w_mps2.norm());
    vz = std::max(vz, std::abs(s.v_w_mps.z()));
    az = std::max(az, std::abs(s.a_w_mps2.z()));
  }
  EXPECT_LE(vmax, opt.limits.max_speed_mps * (1 + 1e-6));
  EXPECT_LE(amax, opt.limits.max_accel_mps2 * (1 + 1e-6));
  if (opt.limits.max_vertical_speed_mps) {
    EXPECT_LE(vz, *opt.limits.max_vertical_speed_mps * (1 + 1e-6));
  }
  if (opt.limits.max_vertical_accel_mps2) {
    EXPECT_LE(az, *opt.limits.max_vertical_accel_mps2 * (1 + 1e-6));
  }
  // The reported maxima are certified bounds: never below what sampling finds.
  EXPECT_GE(r.max_speed_mps, vmax - 1e-9);
  EXPECT_GE(r.max_accel_mps2, amax - 1e-9);
  EXPECT_NEAR(r.duration_s, r.trajectory.duration(), 1e-12);
}

class AllKinds : public ::testing::TestWithParam<SmootherKind> {};

TEST_P(AllKinds, ForestPathIsSafeAndWithinLimits) {
  const SphereWorldChecker world = forestWorld();
  const Path input = forestPath();
  SmoothingOptions opt;
  opt.kind = GetParam();
  opt.limits.max_speed_mps = 5.0;
  opt.limits.max_accel_mps2 = 3.0;
  const SmoothingResult r = smoothPath(input, world, opt);
  ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
  expectSafeAndWithinLimits(r, world, opt, input);
  EXPECT_NEAR(r.length_before_m, pathLength(input), 1e-9);
  if (opt.kind != SmootherKind::None) {
    EXPECT_LT(r.length_after_m, r.length_before_m);
  }
  if (opt.kind == SmootherKind::MinSnap) {
    EXPECT_GT(r.solver_iterations, 0);
    // The min-snap curve passes through every waypoint (at some time).
    for (const Vec3& w : r.waypoints) {
      double best = 1e9;
      for (const auto& s : r.trajectory.sample(0.002)) best = std::min(best, (s.p_w_m - w).norm());
      EXPECT_LT(best, 0.05);
    }
  }
  const Json j = toJson(r);
  EXPECT_TRUE(j.contains("certificate_min_clearance_m"));
  EXPECT_TRUE(j.contains("solver"));
  EXPECT_NE(toJson(opt).dump().find("\"smoother\": \"" + toString(opt.kind) + "\""), std::string::npos);
}

TEST_P(AllKinds, CornerIsRepairedAndSafe) {
  const SphereWorldChecker world = cornerWorld();
  SmoothingOptions opt;
  opt.kind = GetParam();
  const SmoothingResult r = smoothPath(kCornerPath, world, opt);
  ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
  expectSafeAndWithinLimits(r, world, opt, kCornerPath);
}

TEST_P(AllKinds, VerticalLimitsHold) {
  const SphereWorldChecker world = forestWorld();
  const Path input{Vec3(2, 2, 2), Vec3(2, 2, 25), Vec3(30, 2.5, 25), Vec3(30, 2.5, 5)};
  SmoothingOptions opt;
  opt.kind = GetParam();
  opt.limits.max_vertical_speed_mps = 1.0;
  opt.limits.max_vertical_accel_mps2 = 0.5;
  const SmoothingResult r = smoothPath(input, world, opt);
  ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
  expectSafeAndWithinLimits(r, world, opt, input);
  // Time is stretched only as far as needed: some limit is tight.
  const double tight =
      std::max({r.max_speed_mps / opt.limits.max_speed_mps, r.max_accel_mps2 / opt.limits.max_accel_mps2,
                r.max_vertical_speed_mps / 1.0, r.max_vertical_accel_mps2 / 0.5});
  EXPECT_NEAR(tight, 1.0, 1e-3);
}

TEST_P(AllKinds, SameSeedSameBytes) {
  const SphereWorldChecker world = forestWorld();
  SmoothingOptions opt;
  opt.kind = GetParam();
  opt.shortcut.seed = 42;
  const SmoothingResult a = smoothPath(forestPath(), world, opt);
  const SmoothingResult b = smoothPath(forestPath(), world, opt);
  EXPECT_EQ(trajectoryCsv(a.trajectory, 100.0), trajectoryCsv(b.trajectory, 100.0));
  EXPECT_EQ(a.waypoints, b.waypoints);
}

INSTANTIATE_TEST_SUITE_P(Kinds, AllKinds,
                         ::testing::Values(SmootherKind::None, SmootherKind::Shortcut, SmootherKind::BSpline,
                                           SmootherKind::MinSnap),
                         [](const ::testing::TestParamInfo<SmootherKind>& param_info) {
                           return toString(param_info.param);
                         });

TEST(Smoother, MinSnapCornerNeedsRepairsAndWithoutThemFallsBackSafely) {
  const SphereWorldChecker world = cornerWorld();
  SmoothingOptions opt;
  opt.kind = SmootherKind::MinSnap;
  opt.shortcut.margin_m = 0.05;  // hug the ball: the curve then cuts into the shell
  opt.shortcut.densify_spacing_m = 1.0;
  opt.shortcut.random_iterations = 200;
  opt.minsnap.corner_cut_m = 0.0;  // no chamfers: the curve must pass through the corners
  const SmoothingResult repaired = smoothPath(kCornerPath, world, opt);
  ASSERT_EQ(repaired.status, SmoothingStatus::Ok) << repaired.message;
  EXPECT_GT(repaired.repairs, 0);
  expectSafeAndWithinLimits(repaired, world, opt, kCornerPath);

  opt.repair.max_repairs = 0;
  const SmoothingResult failed = smoothPath(kCornerPath, world, opt);
  EXPECT_EQ(failed.status, SmoothingStatus::RepairFailed);
  EXPECT_TRUE(failed.fallback_used);
  EXPECT_NE(failed.message.find("not certified"), std::string::npos) << failed.message;
  expectSafeAndWithinLimits(failed, world, opt, kCornerPath);  // the fallback is the safe polyline
}

// A block fills the inside of a right-angle turn, 3 m from both legs (S = 2.9): no shortcut across
// the corner, and a coarse spline cuts it by ~0.24 h diagonally.
SphereWorldChecker blockCornerWorld() {
  return SphereWorldChecker({}, 2.9, Aabb(Vec3(-15, -15, 0), Vec3(50, 50, 30)), {{Vec3(-10, 3, 0), Vec3(27, 40, 30)}});
}
const Path kBlockCornerPath{Vec3(0, 0, 10), Vec3(15, 0, 10), Vec3(30, 0, 10), Vec3(30, 15, 10), Vec3(30, 30, 10)};

TEST(Smoother, BSplineCornerNeedsRepairs) {
  const SphereWorldChecker world = blockCornerWorld();
  SmoothingOptions opt;
  opt.kind = SmootherKind::BSpline;
  opt.bspline.spacing_m = 8.0;  // coarse control polygon: cuts the corner
  const SmoothingResult r = smoothPath(kBlockCornerPath, world, opt);
  ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
  EXPECT_GT(r.repairs, 0);
  expectSafeAndWithinLimits(r, world, opt, kBlockCornerPath);
  opt.repair.max_repairs = 0;
  const SmoothingResult failed = smoothPath(kBlockCornerPath, world, opt);
  EXPECT_EQ(failed.status, SmoothingStatus::RepairFailed);
  expectSafeAndWithinLimits(failed, world, opt, kBlockCornerPath);
}

TEST(Smoother, MinSnapBlockCornerIsSafe) {
  const SphereWorldChecker world = blockCornerWorld();
  SmoothingOptions opt;
  opt.kind = SmootherKind::MinSnap;
  const SmoothingResult r = smoothPath(kBlockCornerPath, world, opt);
  ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
  expectSafeAndWithinLimits(r, world, opt, kBlockCornerPath);
}

TEST(Smoother, UnsafeInputIsAStatusWithNoTrajectory) {
  const SphereWorldChecker world = cornerWorld();
  const Path through{Vec3(0, 0, 10), Vec3(50, 50, 10)};  // straight through the ball
  for (SmootherKind k : {SmootherKind::None, SmootherKind::MinSnap}) {
    SmoothingOptions opt;
    opt.kind = k;
    const SmoothingResult r = smoothPath(through, world, opt);
    EXPECT_EQ(r.status, SmoothingStatus::InputUnsafe);
    EXPECT_TRUE(r.trajectory.empty());
    EXPECT_NE(r.message.find("segment 0"), std::string::npos) << r.message;
  }
}

TEST(Smoother, ImpossibleLimitsAreClearErrors) {
  const SphereWorldChecker world = cornerWorld();
  auto expectThrowNaming = [&](SmoothingOptions opt, const std::string& field) {
    try {
      smoothPath(kCornerPath, world, opt);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SmoothingOptions o;
  o.limits.max_speed_mps = 0.0;
  expectThrowNaming(o, "max_speed_mps");
  o = {};
  o.limits.max_accel_mps2 = -1.0;
  expectThrowNaming(o, "max_accel_mps2");
  o = {};
  o.limits.max_speed_mps = std::nan("");
  expectThrowNaming(o, "max_speed_mps");
  o = {};
  o.sample_rate_hz = 0.0;
  expectThrowNaming(o, "sample_rate_hz");
  o = {};
  o.sample_rate_hz = 1e9;
  expectThrowNaming(o, "sample_rate_hz");
  o = {};
  o.limits.max_vertical_speed_mps = 0.0;
  expectThrowNaming(o, "max_vertical_speed_mps");
  o = {};
  o.repair.max_repairs = -1;
  expectThrowNaming(o, "max_repairs");
  EXPECT_THROW(smoothPath({Vec3::Zero()}, world, SmoothingOptions{}), InvalidArgument);
  EXPECT_THROW(parseSmootherKind("spline"), InvalidArgument);
  EXPECT_EQ(parseSmootherKind("bspline"), SmootherKind::BSpline);

  // Limits so low that the flight would take longer than max_duration_s: a status, no trajectory.
  SmoothingOptions slow;
  slow.limits.max_speed_mps = 1e-4;
  const SmoothingResult r = smoothPath(kCornerPath, world, slow);
  EXPECT_EQ(r.status, SmoothingStatus::LimitsUnreachable);
  EXPECT_TRUE(r.trajectory.empty());
  EXPECT_NE(r.message.find("max_duration_s"), std::string::npos) << r.message;
}

TEST(Shortcut, ShortensAndStaysCertified) {
  const SphereWorldChecker world = forestWorld();
  const Path input = forestPath();
  ShortcutOptions so;
  so.seed = 5;
  const ShortcutResult r = shortcutPath(input, world, so);
  EXPECT_LT(r.length_after_m, r.length_before_m);
  EXPECT_LT(r.path.size(), input.size());
  EXPECT_EQ(r.path.front(), input.front());
  EXPECT_EQ(r.path.back(), input.back());
  // Safety by the exact analytic distance, not by the checker the shortcutter used: every edge
  // keeps S (to rounding) and stays in the C-space (a box: its vertices inside suffice).
  const std::vector<Ball> balls = forestBalls();
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_GE(exactSegmentClearance(balls, r.path[i], r.path[i + 1]), world.safeDistance() - 1e-9) << "edge " << i;
  for (const Vec3& p : r.path) EXPECT_TRUE(world.cspace().contains(p));
  // The oracle is not vacuous: the straight line start-goal runs through the forest.
  EXPECT_LT(exactSegmentClearance(balls, input.front(), input.back()), world.safeDistance());
  const Path dense = densifyPath(input, 0.5);
  for (std::size_t i = 0; i + 1 < dense.size(); ++i) EXPECT_LE((dense[i + 1] - dense[i]).norm(), 0.5 + 1e-12);
  EXPECT_NEAR(pathLength(dense), pathLength(input), 1e-9);
}

TEST(Smoother, PolylineShortcutsHugSAndPassesOnlyShorten) {
  // The shortcut (polyline) smoother keeps exactly S by default: its path may come closer than
  // S + 0.25 S but never closer than S by the exact oracle; more passes never lengthen it.
  const SphereWorldChecker world = forestWorld();
  const Path input = forestPath();
  SmoothingOptions opt;
  opt.kind = SmootherKind::Shortcut;
  double prev = std::numeric_limits<double>::infinity();
  for (int passes : {1, 2, 3, 5}) {
    opt.shortcut.passes = passes;
    const SmoothingResult r = smoothPath(input, world, opt);
    ASSERT_EQ(r.status, SmoothingStatus::Ok) << r.message;
    expectSafeAndWithinLimits(r, world, opt, input);
    EXPECT_LE(r.length_after_m, prev + 1e-9) << passes << " passes";
    prev = r.length_after_m;
  }
  opt.shortcut.passes = 3;
  const SmoothingResult tight = smoothPath(input, world, opt);
  opt.shortcut.margin_m = 0.25 * world.safeDistance();
  const SmoothingResult wide = smoothPath(input, world, opt);
  EXPECT_LE(tight.length_after_m, wide.length_after_m + 1e-9);
  double closest = 1e9;
  for (const Vec3& p : densifyPath(tight.waypoints, 0.05)) closest = std::min(closest, world.exactDistance(p));
  EXPECT_GE(closest, world.safeDistance() - 1e-9);
  EXPECT_LT(closest, 1.25 * world.safeDistance()) << "default polyline margin is not 0";
  opt.shortcut.passes = 0;
  EXPECT_THROW(smoothPath(input, world, opt), InvalidArgument);
}

TEST(Shortcut, PassesChainSeedsAndStopOnceAPassGainsAtMostOnePermille) {
  // shortcutPath with n passes is pass k = one pass with seed + k on pass k-1's path, stopping
  // after the first pass that shortens the path by <= 0.1 %.
  const SphereWorldChecker world = forestWorld();
  const Path input = forestPath();
  ShortcutOptions one;
  one.seed = 11;
  one.passes = 1;
  ShortcutOptions many = one;
  many.passes = 6;
  const ShortcutResult r = shortcutPath(input, world, many);
  ASSERT_GE(r.passes, 1);
  ASSERT_LE(r.passes, 6);
  Path cur = input;
  std::size_t greedy = 0, random = 0;
  for (int k = 0; k < r.passes; ++k) {
    one.seed = 11 + static_cast<std::uint64_t>(k);
    const ShortcutResult p = shortcutPath(cur, world, one);
    EXPECT_EQ(p.passes, 1);
    const bool gained = p.length_after_m < p.length_before_m * (1.0 - 1e-3);
    if (k + 1 < r.passes) {
      EXPECT_TRUE(gained) << "pass " << k << " gained <= 0.1 % but a later pass ran";
    } else if (r.passes < 6) {
      EXPECT_FALSE(gained) << "stopped after a pass that still gained";
    }
    cur = p.path;
    greedy += p.greedy_shortcuts;
    random += p.random_shortcuts;
  }
  EXPECT_EQ(r.path, cur);
  EXPECT_EQ(r.greedy_shortcuts, greedy);
  EXPECT_EQ(r.random_shortcuts, random);
  EXPECT_NEAR(r.length_before_m, pathLength(input), 1e-12);
  EXPECT_NEAR(r.length_after_m, pathLength(cur), 1e-12);
  many.passes = 0;
  EXPECT_THROW(shortcutPath(input, world, many), InvalidArgument);
  many.passes = 101;
  EXPECT_THROW(shortcutPath(input, world, many), InvalidArgument);
}

TEST(Smoother, OptionsEchoNestsLikeTheOptions) {
  SmoothingOptions o;
  o.limits.max_vertical_speed_mps = 1.5;
  o.shortcut.seed = 77;
  o.minsnap.corner_cut_m = 0.0;
  Json j = toJson(o);
  for (const char* group : {"limits", "shortcut", "minsnap", "bspline", "repair"})
    EXPECT_TRUE(j.contains(group)) << group;
  EXPECT_FALSE(j.contains("max_speed_mps"));  // the limits are echoed once, inside "limits"
  EXPECT_TRUE(j["limits"].contains("max_speed_mps"));
  EXPECT_NE(j["limits"].dump().find("1.5"), std::string::npos) << j["limits"].dump();
  EXPECT_NE(j["shortcut"].dump().find("77"), std::string::npos) << j["shortcut"].dump();
  EXPECT_TRUE(j["minsnap"].contains("corner_cut_m"));
  EXPECT_TRUE(j["repair"].contains("max_repairs"));
}

}  // namespace
}  // namespace torrt
