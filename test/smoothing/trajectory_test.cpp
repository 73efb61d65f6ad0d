// Trajectory evaluation, yaw, time scaling, Bernstein bounds, B-spline and polyline profiles, CSV.
#include "torrt/core/error.hpp"
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/io/trajectory_reader.hpp"
#include "torrt/smoothing/bspline.hpp"
#include "torrt/smoothing/polyline.hpp"
#include "torrt/smoothing/certify.hpp"
#include "torrt/smoothing/limits.hpp"
#include "torrt/smoothing/min_snap.hpp"
#include "torrt/trajectory/flat_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace torrt {
namespace {

Trajectory sampleTrajectory() {
  const Path w{Vec3(0, 0, 10), Vec3(10, 0, 12), Vec3(10, 10, 12), Vec3(0, 12, 10)};
  return minSnapFixedTime(w, {3.0, 3.0, 3.5});
}

TEST(Trajectory, PieceEvaluateMatchesHandPolynomial) {
  PolyPiece p;
  p.duration_s = 2.0;
  p.coeffs.resize(3, 3);
  p.coeffs << 1, 2, 3,  //
      0, 1, 0,          //
      0, 0, 1;
  const double t = 1.5;
  EXPECT_NEAR(p.evaluate(t, 0).x(), 1 + 2 * t + 3 * t * t, 1e-12);
  EXPECT_NEAR(p.evaluate(t, 1).x(), 2 + 6 * t, 1e-12);
  EXPECT_NEAR(p.evaluate(t, 2).x(), 6, 1e-12);
  EXPECT_NEAR(p.evaluate(t, 3).x(), 0, 1e-12);
  EXPECT_NEAR(p.evaluate(t, 0).z(), t * t, 1e-12);
}

TEST(Trajectory, RejectsNonPositiveDurations) {
  PolyPiece p;
  p.duration_s = 0.0;
  p.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 2);
  EXPECT_THROW(Trajectory({p}), InvalidArgument);
}

TEST(Trajectory, TimeScalingScalesDerivatives) {
  const Trajectory a = sampleTrajectory();
  const Trajectory b = a.timeScaled(2.0);
  EXPECT_NEAR(b.duration(), 2.0 * a.duration(), 1e-12);
  for (double t = 0.0; t < a.duration(); t += 0.37) {
    EXPECT_LT((b.evaluate(2 * t) - a.evaluate(t)).norm(), 1e-9);
    EXPECT_LT((b.evaluate(2 * t, 1) - a.evaluate(t, 1) / 2.0).norm(), 1e-9);
    EXPECT_LT((b.evaluate(2 * t, 2) - a.evaluate(t, 2) / 4.0).norm(), 1e-9);
  }
}

TEST(Trajectory, YawFacesVelocityAndYawRateIsItsDerivative) {
  const Trajectory traj = sampleTrajectory();
  for (double t = 0.2; t < traj.duration() - 0.2; t += 0.31) {
    const Vec3 v = traj.evaluate(t, 1);
    if (std::hypot(v.x(), v.y()) < 0.1) continue;
    EXPECT_NEAR(traj.yaw(t), std::atan2(v.y(), v.x()), 1e-12);
    const double h = 1e-5;
    const double dyaw = std::remainder(traj.yaw(t + h) - traj.yaw(t - h), 2 * kPi) / (2 * h);
    EXPECT_NEAR(traj.yawRate(t), dyaw, 1e-4 * std::max(1.0, std::abs(dyaw)));
  }
  // At rest the heading is the direction of departure (start) and of arrival (end).
  EXPECT_NEAR(traj.yaw(0.0), traj.yaw(1e-3), 1e-2);
  EXPECT_NEAR(traj.yaw(traj.duration()), traj.yaw(traj.duration() - 1e-3), 1e-2);
  const Path line{Vec3::Zero(), Vec3(-5, 5, 0)};
  const Trajectory straight = minSnapFixedTime(line, {2.0});
  EXPECT_NEAR(straight.yaw(0.0), 0.75 * kPi, 1e-9);
  EXPECT_NEAR(straight.yaw(2.0), 0.75 * kPi, 1e-9);
}

TEST(Trajectory, FixedYaw) {
  Trajectory traj = sampleTrajectory();
  traj.setYaw(YawMode::Fixed, 1.25);
  const auto s = traj.sampleAt(2.0);
  EXPECT_DOUBLE_EQ(s.yaw_rad, 1.25);
  EXPECT_DOUBLE_EQ(s.yaw_rate_radps, 0.0);
  EXPECT_EQ(parseYawMode("fixed"), YawMode::Fixed);
  EXPECT_EQ(parseYawMode("velocity"), YawMode::FaceVelocity);
  EXPECT_THROW(parseYawMode("north"), InvalidArgument);
}

TEST(Trajectory, SampleEndsExactlyAtTheEnd) {
  const Trajectory traj = sampleTrajectory();
  const auto s = traj.sample(0.01);
  ASSERT_GE(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(s.back().t_s, traj.duration());
  for (std::size_t i = 1; i + 1 < s.size(); ++i) EXPECT_NEAR(s[i].t_s - s[i - 1].t_s, 0.01, 1e-9);
  EXPECT_THROW(traj.sample(0.0), InvalidArgument);
}

TEST(Trajectory, ArcLengthOfAStraightLine) {
  const Trajectory traj = minSnapFixedTime({Vec3::Zero(), Vec3(3, 4, 0)}, {2.0});
  EXPECT_NEAR(traj.arcLength(), 5.0, 1e-9);
}

TEST(Bounds, BernsteinBoundIsAnUpperBoundAndTight) {
  // q(u) = -(u - 0.3)^2 (u - 0.9) on [0, 1], interior maximum.
  Eigen::VectorXd c(4);
  c << 0.081, -0.69, 1.5, -1.0;  // -(u^3 - 1.5u^2 + 0.69u - 0.081)
  double sampled = -1e9;
  for (int i = 0; i <= 100000; ++i) {
    const double u = i / 100000.0;
    sampled = std::max(sampled, c(0) + u * (c(1) + u * (c(2) + u * c(3))));
  }
  const double b = polynomialMaxBound(c, 1e-9);
  EXPECT_GE(b, sampled - 1e-12);
  EXPECT_LE(b, sampled + 1e-8);
}

TEST(Bounds, LimitBoundsOfTheRestToRestPolynomial) {
  // p = L * (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7): peak speed 35/16 L/T at s = 1/2.
  const double len = 10.0, t = 4.0;
  const Trajectory traj = minSnapFixedTime({Vec3::Zero(), Vec3(len, 0, 0)}, {t});
  const LimitBounds b = trajectoryLimitBounds(traj, 1e-6);
  EXPECT_NEAR(b.max_speed_mps, 35.0 / 16.0 * len / t, 1e-5);
  EXPECT_NEAR(b.max_vertical_speed_mps, 0.0, 1e-12);
  KinematicLimits l;
  l.max_speed_mps = 1.0;
  l.max_accel_mps2 = 100.0;
  EXPECT_NEAR(limitStretch(b, l), b.max_speed_mps, 1e-12);
}

TEST(BSpline, RestAtTheEndsAndC2) {
  Path q{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(3, 0, 0),
         Vec3(6, 1, 0), Vec3(9, 4, 0), Vec3(9, 4, 0), Vec3(9, 4, 0)};
  const Trajectory traj = uniformCubicBSpline(q, 0.7);
  EXPECT_EQ(traj.pieceCount(), q.size() - 3);
  EXPECT_LT(traj.evaluate(0.0).norm(), 1e-12);
  EXPECT_LT(traj.evaluate(0.0, 1).norm(), 1e-12);
  EXPECT_LT(traj.evaluate(0.0, 2).norm(), 1e-12);
  EXPECT_LT((traj.evaluate(traj.duration()) - Vec3(9, 4, 0)).norm(), 1e-9);
  EXPECT_LT(traj.evaluate(traj.duration(), 1).norm(), 1e-9);
  for (std::size_t i = 0; i + 1 < traj.pieceCount(); ++i)
    for (int r = 0; r <= 2; ++r) {
      const auto& a = traj.pieces()[i];
      const auto& b = traj.pieces()[i + 1];
      EXPECT_LT((a.evaluate(a.duration_s, r) - b.evaluate(0.0, r)).norm(), 1e-9) << i << " " << r;
    }
}

TEST(Polyline, TrapezoidRespectsLimitsAndStaysOnThePath) {
  const Path w{Vec3(0, 0, 0), Vec3(20, 0, 0), Vec3(20, 0.5, 0), Vec3(20, 0.5, 30)};
  KinematicLimits l;
  l.max_speed_mps = 4.0;
  l.max_accel_mps2 = 2.0;
  l.max_vertical_speed_mps = 1.5;
  const Trajectory traj = polylineTrajectory(w, l);
  const LimitBounds b = trajectoryLimitBounds(traj);
  EXPECT_LE(b.max_speed_mps, 4.0 + 1e-9);
  EXPECT_NEAR(b.max_speed_mps, 4.0, 1e-6);  // the 20 m leg is long enough to cruise
  EXPECT_LE(b.max_accel_mps2, 2.0 + 1e-9);
  EXPECT_LE(b.max_vertical_speed_mps, 1.5 + 1e-9);
  EXPECT_TRUE(withinLimits(b, l));
  EXPECT_LT((traj.evaluate(traj.duration()) - w.back()).norm(), 1e-9);
  for (const auto& s : traj.sample(0.05)) {
    // Distance to the polyline is ~0.
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      const Vec3 d = w[i + 1] - w[i];
      const double f = std::clamp((s.p_w_m - w[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s.p_w_m - (w[i] + f * d)).norm());
    }
    EXPECT_LT(best, 1e-9);
  }
}

TEST(TrajectoryCsv, HeaderRowsOffsetAndDeterminism) {
  const Trajectory traj = sampleTrajectory();
  const Vec3 offset(85000.0, 445000.0, 0.0);
  const std::string csv = trajectoryCsv(traj, 100.0, offset);
  std::istringstream is(csv);
  std::string line, last;
  std::getline(is, line);
  EXPECT_EQ(line, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps");
  std::size_t rows = 0;
  std::string first;
  while (std::getline(is, line)) {
    if (rows == 0) first = line;
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, traj.sample(0.01).size());
  EXPECT_EQ(first.substr(0, first.find(',', first.find(',') + 1)), "0.000000,85000.000000");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f,", traj.duration());
  EXPECT_EQ(last.substr(0, std::string(buf).size()), buf);
  EXPECT_EQ(csv, trajectoryCsv(traj, 100.0, offset));
  EXPECT_EQ(csv.find("-0.000000"), std::string::npos);
  EXPECT_THROW(trajectoryCsv(traj, 0.0), InvalidArgument);
  EXPECT_EQ(trajectoryCsv(Trajectory(), 100.0), std::string(trajectoryCsvHeader()) + "\n");
}

}  // namespace
}  // namespace torrt

namespace torrt {
namespace {

TEST(BSpline, NonUniformWithEqualKnotsIsTheUniformSpline) {
  const Path q{Vec3(0, 0, 0),  Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(3, 1, 0),
               Vec3(6, -1, 2), Vec3(9, 4, 0), Vec3(9, 4, 0), Vec3(9, 4, 0)};
  const Trajectory a = uniformCubicBSpline(q, 0.8);
  const Trajectory b = cubicBSpline(q, std::vector<double>(q.size() + 3, 0.8));
  ASSERT_EQ(a.pieceCount(), b.pieceCount());
  for (double t = 0.0; t <= a.duration(); t += 0.05)
    for (int r = 0; r <= 3; ++r) EXPECT_LT((a.evaluate(t, r) - b.evaluate(t, r)).norm(), 1e-9) << t << " " << r;
}

TEST(BSpline, NonUniformIsC2AndStartsAtRest) {
  const Path q{Vec3(0, 0, 0), Vec3(0, 0, 0),  Vec3(0, 0, 0),  Vec3(3, 1, 0), Vec3(6, -1, 2),
               Vec3(9, 4, 0), Vec3(12, 4, 1), Vec3(12, 4, 1), Vec3(12, 4, 1)};
  std::vector<double> iv{0.5, 0.5, 0.5, 0.5, 1.7, 0.3, 2.0, 0.9, 1.1, 1.1, 1.1, 1.1};
  const Trajectory traj = cubicBSpline(q, iv);
  EXPECT_LT(traj.evaluate(0.0).norm(), 1e-12);
  EXPECT_LT(traj.evaluate(0.0, 1).norm(), 1e-9);
  EXPECT_LT(traj.evaluate(0.0, 2).norm(), 1e-9);
  EXPECT_LT((traj.evaluate(traj.duration()) - q.back()).norm(), 1e-9);
  EXPECT_LT(traj.evaluate(traj.duration(), 1).norm(), 1e-9);
  for (std::size_t i = 0; i + 1 < traj.pieceCount(); ++i)
    for (int r = 0; r <= 2; ++r) {
      const auto& a = traj.pieces()[i];
      const auto& b = traj.pieces()[i + 1];
      EXPECT_LT((a.evaluate(a.duration_s, r) - b.evaluate(0.0, r)).norm(),
                1e-8 * std::max(1.0, b.evaluate(0.0, r).norm()))
          << i << " " << r;
    }
  EXPECT_THROW(cubicBSpline(q, std::vector<double>(3, 1.0)), InvalidArgument);
}

TEST(FlatState, WrapAngleIsExactInsideTheRangeAndMapsToMinusPiExclusive) {
  // Angles already in (-pi, pi] come back bit for bit (a wrap through angle + pi would round them:
  // 1e-20 became 0 and 0.1 lost its last bits).
  for (double a : {0.0, 1e-20, -1e-20, 0.1, -0.1, 1.0, -3.0, 3.14159, kPi}) EXPECT_EQ(wrapAngle(a), a) << a;
  EXPECT_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(100.0), 100.0 - 32.0 * kPi, 1e-12);
  for (double a = -20.0; a <= 20.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-12);
  }
}

TEST(TrajectoryCsv, OneColumnTableForWriterAndReader) {
  // The header is the table's names; every table field is a distinct member of FlatState; a
  // written file reads back as the sampled states (6 decimals).
  const auto& names = trajectoryCsvColumns();
  ASSERT_EQ(names.size(), kTrajectoryCsvColumnCount);
  std::string joined;
  for (const auto& n : names) joined += (joined.empty() ? "" : ",") + n;
  EXPECT_EQ(trajectoryCsvHeader(), joined);
  EXPECT_EQ(joined, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps");
  FlatState s;
  for (std::size_t c = 0; c < kTrajectoryCsvColumnCount; ++c) trajectoryCsvField(s, c) = static_cast<double>(c + 1);
  EXPECT_EQ(s.t_s, 1.0);
  EXPECT_EQ(s.p_w_m, Vec3(2, 3, 4));
  EXPECT_EQ(s.v_w_mps, Vec3(5, 6, 7));
  EXPECT_EQ(s.a_w_mps2, Vec3(8, 9, 10));
  EXPECT_EQ(s.yaw_rad, 11.0);
  EXPECT_EQ(s.yaw_rate_radps, 12.0);
  EXPECT_THROW(trajectoryCsvField(s, kTrajectoryCsvColumnCount), InvalidArgument);

  const Trajectory traj = sampleTrajectory();
  const Vec3 offset(100.0, -50.0, 2.0);
  const std::vector<FlatState> rows = parseTrajectoryCsv(trajectoryCsv(traj, 20.0, offset), "mem.csv");
  const std::vector<FlatState> want = traj.sample(1.0 / 20.0);
  ASSERT_EQ(rows.size(), want.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    FlatState w = want[i];
    w.p_w_m += offset;
    for (std::size_t c = 0; c < kTrajectoryCsvColumnCount; ++c)
      EXPECT_NEAR(trajectoryCsvField(rows[i], c), trajectoryCsvField(w, c), 5e-7) << "row " << i << " " << names[c];
  }
}

TEST(KinematicLimits, AlongADirectionAppliesTheVerticalLimitsOverUz) {
  KinematicLimits l;
  l.max_speed_mps = 5.0;
  l.max_accel_mps2 = 3.0;
  DirectionalLimits d = l.along(Vec3(0, 0, 2));  // no vertical limits: the norm limits everywhere
  EXPECT_EQ(d.speed_mps, 5.0);
  EXPECT_EQ(d.accel_mps2, 3.0);
  l.max_vertical_speed_mps = 1.0;
  l.max_vertical_accel_mps2 = 0.5;
  d = l.along(Vec3(3, 4, 0));  // horizontal: unaffected
  EXPECT_EQ(d.speed_mps, 5.0);
  EXPECT_EQ(d.accel_mps2, 3.0);
  d = l.along(Vec3(0, 0, -7));  // straight down: the vertical limits
  EXPECT_DOUBLE_EQ(d.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(d.accel_mps2, 0.5);
  d = l.along(Vec3(3, 0, 4));  // u_z = 0.8: v_z = 0.8 v
  EXPECT_DOUBLE_EQ(d.speed_mps, 1.0 / 0.8);
  EXPECT_DOUBLE_EQ(d.accel_mps2, 0.5 / 0.8);
  d = l.along(Vec3(100, 0, 1));  // nearly level: the norm limits bind
  EXPECT_EQ(d.speed_mps, 5.0);
  EXPECT_EQ(d.accel_mps2, 3.0);
  EXPECT_NO_THROW(l.validate());
  l.max_vertical_speed_mps = -1.0;
  try {
    l.validate("limits.");
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("limits.max_vertical_speed_mps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace torrt
