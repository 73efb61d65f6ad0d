// Reference trajectories: Hermite interpolation of sampled rows, the trajectory.csv reader, and the
// adapter for smoothing/ trajectories (including the smoother's own CSV writer).
#include "torrt/core/error.hpp"
#include "torrt/io/svg.hpp"
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/io/trajectory_reader.hpp"
#include "torrt/sim/reference.hpp"
#include "torrt/smoothing/min_snap.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

TEST(SampledTrajectory, HermiteIsExactForCubicsAndHoldsTheEnds) {
  // p(t) = (t^3, 2 t^2 - t, 5), sampled at uneven times with exact velocities.
  const auto p = [](double t) { return Vec3(t * t * t, 2 * t * t - t, 5.0); };
  const auto v = [](double t) { return Vec3(3 * t * t, 4 * t - 1, 0.0); };
  std::vector<FlatState> rows;
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0}) {
    FlatState s;
    s.t_s = t;
    s.p_w_m = p(t);
    s.v_w_mps = v(t);
    s.a_w_mps2 = Vec3(6 * t, 4, 0);
    rows.push_back(s);
  }
  const SampledTrajectory traj(rows);
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    const FlatState s = traj.evaluate(t);
    EXPECT_LT((s.p_w_m - p(t)).norm(), 1e-12) << t;
    EXPECT_LT((s.v_w_mps - v(t)).norm(), 1e-11) << t;
    EXPECT_LT((s.a_w_mps2 - Vec3(6 * t, 4, 0)).norm(), 1e-12) << t;  // linear is exact here
  }
  const FlatState after = traj.evaluate(5.0);
  EXPECT_LT((after.p_w_m - p(2.0)).norm(), 1e-12);
  EXPECT_EQ(after.v_w_mps, Vec3::Zero());
  EXPECT_EQ(after.a_w_mps2, Vec3::Zero());
}

TEST(SampledTrajectory, YawInterpolatesAcrossTheSeam) {
  std::vector<FlatState> rows(2);
  rows[0].t_s = 0.0;
  rows[0].yaw_rad = kPi - 0.1;
  rows[1].t_s = 1.0;
  rows[1].yaw_rad = -kPi + 0.1;
  const SampledTrajectory traj(rows);
  const FlatState mid = traj.evaluate(0.5);
  EXPECT_NEAR(std::abs(mid.yaw_rad), kPi, 1e-9);  // through +-pi, not through 0
  EXPECT_GT(mid.yaw_rate_radps, 0.0);
}

TEST(SampledTrajectory, RejectsBadSamples) {
  std::vector<FlatState> rows(2);
  rows[0].t_s = 1.0;
  rows[1].t_s = 1.0;
  EXPECT_THROW(SampledTrajectory{rows}, InvalidArgument);
  rows[1].t_s = 2.0;
  rows[1].v_w_mps.x() = std::nan("");
  EXPECT_THROW(SampledTrajectory{rows}, InvalidArgument);
  EXPECT_THROW(SampledTrajectory{std::vector<FlatState>{}}, InvalidArgument);
}

TEST(TrajectoryReader, ColumnsByNameOptionalYawAndComments) {
  const std::string text =
      "# written by hand\n"
      "x_m,y_m,z_m,t_s,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,extra\n"
      "1,2,3,0,0.5,0,0,0,0,0,foo\r\n"
      "\n"
      "1.5,2,3,+1.0,0.5,0,0,0,0,0,bar\n";
  const auto rows = parseTrajectoryCsv(text, "hand.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].t_s, 1.0);
  EXPECT_EQ(rows[1].p_w_m, Vec3(1.5, 2, 3));
  EXPECT_EQ(rows[0].v_w_mps, Vec3(0.5, 0, 0));
  EXPECT_EQ(rows[0].yaw_rad, 0.0);
}

TEST(TrajectoryReader, ErrorsNameFileLineColumnAndValue) {
  const std::string h = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps\n";
  const auto message = [](const std::string& text) {
    try {
      parseTrajectoryCsv(text, "f.csv");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(h + "0,0,0,0,0,0,0,0,0,0,0,inf\n"),
            "f.csv: line 2, column yaw_rate_radps: 'inf' is not a finite number");
  EXPECT_EQ(message(h + "0,0,0,0,0,0,0,0,0,0,0,0\n-1,0,0,0,0,0,0,0,0,0,0,0\n"),
            "f.csv: line 3, column t_s: time -1 is not greater than the previous time 0");
  EXPECT_NE(message("t_s,x_m\n0,0\n").find("missing column 'y_m'"), std::string::npos);
  EXPECT_NE(message(h + "0,0,0,0\n").find("line 2: 4 fields"), std::string::npos);
  EXPECT_NE(message(std::string("t_s,x\0m", 7)).find("binary"), std::string::npos);
  EXPECT_THROW(readTrajectoryCsv("/nonexistent/trajectory.csv"), IoError);
}

TEST(TrajectoryReader, ReadsWhatTheSmootherWritesAndMatchesTheTrajectory) {
  const Path wps{Vec3(0, 0, 10), Vec3(12, 3, 12), Vec3(20, 15, 11)};
  const Trajectory traj = minSnapFixedTime(wps, {4.0, 4.0});
  const Vec3 offset(512000.0, 5403000.0, 0.0);  // file coordinates of a UTM map
  const auto rows = parseTrajectoryCsv(trajectoryCsv(traj, 100.0, offset), "trajectory.csv");
  const SampledTrajectory sampled(rows);
  const PolynomialReference exact(traj);
  EXPECT_NEAR(sampled.endTime(), exact.endTime(), 1e-6);
  for (double t = 0.0; t <= traj.duration(); t += 0.037) {
    const FlatState a = sampled.evaluate(t), b = exact.evaluate(t);
    // 6 decimals in the file and cubic interpolation between 10 ms rows.
    EXPECT_LT((a.p_w_m - offset - b.p_w_m).norm(), 1e-5) << t;
    EXPECT_LT((a.v_w_mps - b.v_w_mps).norm(), 5e-4) << t;  // d/dt of 1e-6-rounded positions, 10 ms apart
    EXPECT_LT((a.a_w_mps2 - b.a_w_mps2).norm(), 1e-3) << t;
    EXPECT_NEAR(wrapAngle(a.yaw_rad - b.yaw_rad), 0.0, 1e-4) << t;
  }
}

TEST(Svg, DeterministicAndRejectsMismatchedSeries) {
  SvgSeries s{"a", {0, 1, 2}, {0, 1, 4}, "#ff0000", 1.5, false, "", 1.0};
  SvgPlotOptions o;
  o.title = "t <&>";
  const std::string a = svgLinePlot({s}, o), b = svgLinePlot({s}, o);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("<polyline"), std::string::npos);
  EXPECT_NE(a.find("t &lt;&amp;&gt;"), std::string::npos);
  s.y.pop_back();
  EXPECT_THROW(svgLinePlot({s}, o), InvalidArgument);
}

}  // namespace
}  // namespace torrt
