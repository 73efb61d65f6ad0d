// pathClearance against hand-computed distances and against a dense brute-force sampling that
// shares no code with it (test/support/oracle).
#include "support/oracle.hpp"

#include "torrt/analysis/path_clearance.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

MapPtr mapOf(const std::vector<Vec3>& pts) { return PointCloudMap::fromPoints(pts, CleaningOptions{}, "test"); }

TEST(PathClearance, HandCasesFull3dAndColumns) {
  // One point at (0, 0, 10); a segment passing 3 m beside it at its height, then one 4 m above.
  const MapPtr m = mapOf({Vec3(0, 0, 10), Vec3(50, 50, 0)});
  const Path beside{Vec3(-10, 3, 10), Vec3(10, 3, 10)};
  const PathClearance r = pathClearance(*m, MapKind::Full3d, beside);
  EXPECT_NEAR(r.clearance_m, 3.0, 1e-12);
  EXPECT_EQ(r.segment, 0u);
  EXPECT_NEAR(r.fraction, 0.5, 1e-12);
  EXPECT_NEAR((r.at - Vec3(0, 3, 10)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.obstacle - Vec3(0, 0, 10)).norm(), 0.0, 1e-6);
  // Airborne: the column below the point. A segment at height 5 passing 3 m beside the column
  // is 3 m from it, though 5.83 m from the point itself.
  const Path low{Vec3(-10, 3, 5), Vec3(10, 3, 5)};
  EXPECT_NEAR(pathClearance(*m, MapKind::Full3d, low).clearance_m, std::sqrt(9.0 + 25.0), 1e-9);
  EXPECT_NEAR(pathClearance(*m, MapKind::Airborne, low).clearance_m, 3.0, 1e-9);
  // A descending segment that passes over the top and then beside the column.
  const Path dive{Vec3(-6, 1, 14), Vec3(6, 1, 2)};
  EXPECT_NEAR(pathClearance(*m, MapKind::Airborne, dive).clearance_m, 1.0, 1e-9);
  // Over the top only: the distance to the top point.
  const Path over{Vec3(-10, 0, 14), Vec3(10, 0, 14)};
  EXPECT_NEAR(pathClearance(*m, MapKind::Airborne, over).clearance_m, 4.0, 1e-9);
  // A single point is a path too.
  EXPECT_NEAR(pathClearance(*m, MapKind::Airborne, Path{Vec3(0, 2, 3)}).clearance_m, 2.0, 1e-9);
}

TEST(PathClearance, CapAndErrors) {
  const MapPtr m = mapOf({Vec3(0, 0, 0), Vec3(1, 1, 1)});
  const PathClearance r = pathClearance(*m, MapKind::Full3d, Path{Vec3(500, 0, 0), Vec3(600, 0, 0)}, 50.0);
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.clearance_m, 50.0);
  EXPECT_THROW(pathClearance(*m, MapKind::Full3d, Path{}), InvalidArgument);
  EXPECT_THROW(pathClearance(*m, MapKind::Full3d, Path{Vec3(0, 0, std::nan(""))}), InvalidArgument);
  EXPECT_THROW(pathClearance(*m, MapKind::Full3d, Path{Vec3(0, 0, 0)}, 0.0), InvalidArgument);
}

TEST(PathClearance, AgreesWithDenseBruteForce) {
  // A random cloud of "trees" and random polylines among them: the exact answer is at most the
  // minimum over dense samples, and at least that minus half the sample spacing (the distance is
  // 1-Lipschitz along the path).
  Rng rng(11);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(uniformVec(rng, Vec3(0, 0, 0), Vec3(60, 60, 15)));
  const MapPtr m = mapOf(pts);
  const double spacing = 0.005;
  for (MapKind kind : {MapKind::Full3d, MapKind::Airborne})
    for (int trial = 0; trial < 12; ++trial) {
      Path path;
      for (int k = 0; k < 4; ++k) path.push_back(uniformVec(rng, Vec3(5, 5, 2), Vec3(55, 55, 20)));
      const double exact = pathClearance(*m, kind, path).clearance_m;
      const double sampled = test::bruteMinClearance(m->points(), kind, path, spacing);
      EXPECT_LE(exact, sampled + 1e-9) << "trial " << trial;
      EXPECT_GE(exact, sampled - 0.5 * spacing - 1e-6) << "trial " << trial;
    }
}

TEST(PathClearance, NearAndFarReachesOnAMapOfManyRuns) {
  // Ground every 3 m over 402 x 402 m in row order (so each run of PointCloudMap::kRunLength
  // points covers a few rows), with a hole 30 m wider than the indexed region on each side; in
  // the hole a tower up to 30 m, and a pole appended last, in the last run.
  std::vector<Vec3> pts;
  for (int j = 0; j <= 134; ++j)
    for (int i = 0; i <= 134; ++i)
      if (std::max(std::abs(3.0 * i - 200.0), std::abs(3.0 * j - 200.0)) > 80.0)
        pts.emplace_back(3.0 * i, 3.0 * j, 0.0);
  for (int k = 0; k <= 60; ++k) pts.emplace_back(200.0, 200.0, 0.5 * k);
  for (int k = 0; k <= 24; ++k) pts.emplace_back(205.0, 195.0, 0.5 * k);
  const MapPtr m = mapOf(pts);
  ASSERT_GE(m->runBoxes().size(), 4u);
  const Aabb region(Vec3(150, 150, 0), Vec3(250, 250, 150));
  const std::vector<Path> paths = {
      {Vec3(160, 203, 10), Vec3(240, 203, 10)},                     // 3 m beside the tower: the near grid
      {Vec3(160, 160, 9), Vec3(205, 195, 14), Vec3(240, 240, 14)},  // over the pole's top
      {Vec3(152, 240, 5), Vec3(152, 248, 5)},                       // the hole's edge, 32 m away: the far grid
      {Vec3(150, 250, 140), Vec3(250, 150, 140)},                   // beyond the 100 m cap
  };
  // And an index whose near grid holds the whole map already (its region covers it).
  const Aabb whole(m->bounds().min_m, m->bounds().max_m + Vec3(0, 0, 150));
  for (MapKind kind : {MapKind::Full3d, MapKind::Airborne}) {
    std::vector<double> sampled;
    for (const Path& path : paths)
      sampled.push_back(std::min(100.0, test::bruteMinClearance(m->points(), kind, path, 0.05)));
    for (const bool covers : {false, true}) {
      const ClearanceIndex index(*m, kind, covers ? whole : region);
      for (std::size_t p = 0; p < paths.size(); ++p) {
        const PathClearance got = index.path(paths[p]);
        const std::string what = "path " + std::to_string(p) + ", " + toString(kind) + (covers ? ", whole map" : "");
        EXPECT_LE(got.clearance_m, sampled[p] + 1e-9) << what;
        EXPECT_GE(got.clearance_m, sampled[p] - 0.025 - 1e-6) << what;
        EXPECT_EQ(got.capped, p == 3) << what;
      }
    }
  }
}

TEST(TrajectoryClearance, IsALowerBoundWithinTwoChordBoundsOfTheBruteForceTruth) {
  // A curved trajectory (a parabola: constant acceleration, so max |a| is known exactly) through
  // a random cloud. The truth is bracketed independently: the curve's own points, 1 ms apart,
  // give an upper bound; the exact brute-force bracket of the polyline through them, less that
  // polyline's sagitta, a lower one. The report (the chords every dt less |a| dt^2 / 8) must be
  // below the truth and, since the chords stray at most that far either way, within twice the
  // bound of it.
  Rng rng(17);
  std::vector<Vec3> pts;
  for (int i = 0; i < 600; ++i) pts.push_back(uniformVec(rng, Vec3(0, -10, 0), Vec3(40, 30, 20)));
  const MapPtr m = mapOf(pts);
  PolyPiece piece;
  piece.duration_s = 10.0;
  piece.coeffs.resize(3, 3);
  piece.coeffs.col(0) = Vec3(2, 0, 12);
  piece.coeffs.col(1) = Vec3(3.6, 3.0, -0.4);
  piece.coeffs.col(2) = Vec3(0, -0.25, 0.02);  // |a| = 2 |c2|
  const Trajectory traj({piece});
  const double a_max = 2.0 * piece.coeffs.col(2).norm();
  for (const MapKind kind : {MapKind::Full3d, MapKind::Airborne}) {
    for (const double dt : {0.01, 0.2}) {
      const TrajectoryClearance got = trajectoryClearance(*m, kind, traj, a_max, dt);
      const std::string what = toString(kind) + ", dt " + std::to_string(dt);
      EXPECT_DOUBLE_EQ(got.chord_bound_m, a_max * dt * dt / 8.0) << what;
      Path fine;
      for (const FlatState& st : traj.sample(0.001)) fine.push_back(st.p_w_m);
      // Vertices only (spacing far above the 1 ms steps): points of the curve itself.
      const double upper = test::bruteMinClearance(m->points(), kind, fine, 1e9);
      const double fine_sagitta = a_max * 0.001 * 0.001 / 8.0;
      const double lower = test::bruteClearanceBracket(m->points(), kind, fine, 1e9, 1e-7).lower - fine_sagitta;
      ASSERT_LT(upper, 5.0) << what << ": the cloud must come near the curve";
      ASSERT_GE(upper, lower) << what;
      EXPECT_LE(got.clearance_m, upper) << what << ": above the truth";
      // (lower is within the bracket's 1e-7 and two fine sagittas of the truth)
      EXPECT_LE(got.clearance_m, lower + 1e-7 + 2.0 * fine_sagitta + 1e-12) << what << ": above the truth";
      EXPECT_GT(got.clearance_m, 0.0) << what << ": the curve must not touch the map (the checks below assume so)";
      EXPECT_GE(got.clearance_m, lower - 2.0 * got.chord_bound_m - 1e-7) << what;
      // Where it says: a point of a chord, within the bound of the curve at t_s, at the chord's
      // clearance (the report plus the bound, unless clamped at 0).
      EXPECT_GE(got.t_s, 0.0);
      EXPECT_LE(got.t_s, traj.duration());
      EXPECT_LE((traj.evaluate(got.t_s) - got.at).norm(), got.chord_bound_m + 1e-9) << what;
      EXPECT_NEAR(test::bruteClearance(m->points(), kind, got.at), got.clearance_m + got.chord_bound_m, 1e-6) << what;
    }
  }
  EXPECT_THROW(trajectoryClearance(*m, MapKind::Full3d, Trajectory(), 1.0), InvalidArgument);
  EXPECT_THROW(trajectoryClearance(*m, MapKind::Full3d, traj, -1.0), InvalidArgument);
  EXPECT_THROW(trajectoryClearance(*m, MapKind::Full3d, traj, 1.0, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace torrt
