// Closed-form cases for the rigid-body model: hover, free fall (with and without drag), torque-
// free rotation, and the conversions between eqs. 5, 6 and 7.
#include "torrt/core/error.hpp"
#include "torrt/dynamics/quadrotor.hpp"
#include "torrt/sim/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

Eigen::VectorXd integrateOpenLoop(const QuadrotorParams& params, const QuadState& x0, const Wrench& w, const Vec3& wind,
                                  double t_end, const IntegratorOptions& opts = {}) {
  OdeIntegrator integ(
      QuadState::kSize,
      [&](double, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
        ydot = quadrotorDerivative(params, y, w, wind);
        return true;
      },
      opts);
  Eigen::VectorXd y = x0.toVector();
  integ.reset(0.0, y);
  EXPECT_TRUE(integ.advance(t_end, y)) << integ.lastError();
  EXPECT_DOUBLE_EQ(integ.time(), t_end);
  return y;
}

TEST(QuadrotorParams, DefaultsAreValidAndRealistic) {
  const QuadrotorParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_NEAR(p.mass_kg, 1.0, 1e-12);
  const double thrust_to_weight = 4.0 * p.rotorThrustMaxN() / p.hoverThrustN();
  EXPECT_GT(thrust_to_weight, 1.8);
  EXPECT_LT(thrust_to_weight, 2.5);
}

TEST(QuadrotorParams, ValidateNamesTheField) {
  QuadrotorParams p;
  p.mass_kg = -1.0;
  try {
    p.validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos) << e.what();
  }
  QuadrotorParams q;
  q.rotor_speed_max_radps = 200.0;  // cannot lift 1 kg
  EXPECT_THROW(q.validate(), InvalidArgument);
}

TEST(QuadrotorDynamics, HoverIsAnEquilibrium) {
  const QuadrotorParams p;
  QuadState x;
  x.p_w_m = Vec3(3.0, -2.0, 10.0);
  x.q_wb = quaternionFromEuler(Vec3(0.0, 0.0, 1.1));  // any yaw
  Wrench w;
  w.thrust_N = p.hoverThrustN();
  const QuadState::Vector dx = quadrotorDerivative(p, x.toVector(), w);
  EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-12) << dx.transpose();

  // Through the rotors: four equal thrusts give zero moments.
  const Wrench w4 = wrenchFromRotorThrusts(p, Vec4::Constant(p.hoverThrustN() / 4.0));
  EXPECT_NEAR(w4.thrust_N, p.hoverThrustN(), 1e-12);
  EXPECT_LT(w4.moment_b_Nm.norm(), 1e-15);

  // Integrated for 10 s: no drift.
  const Eigen::VectorXd y = integrateOpenLoop(p, x, w, Vec3::Zero(), 10.0);
  EXPECT_LT((y.head<3>() - x.p_w_m).norm(), 1e-9);
  EXPECT_LT(y.segment<3>(3).norm(), 1e-9);
}

TEST(QuadrotorDynamics, FreeFallMatchesClosedForm) {
  QuadrotorParams p;
  p.linear_drag_Ns_per_m.setZero();
  QuadState x;
  x.p_w_m = Vec3(1.0, 2.0, 100.0);
  x.v_w_mps = Vec3(3.0, -1.0, 4.0);
  const double t = 2.5;
  IntegratorOptions tight;
  tight.rel_tol = 1e-10;
  tight.abs_tol = 1e-10;
  const Eigen::VectorXd y = integrateOpenLoop(p, x, Wrench{}, Vec3::Zero(), t, tight);
  const Vec3 g(0.0, 0.0, -p.gravity_mps2);
  const Vec3 p_exact = x.p_w_m + x.v_w_mps * t + 0.5 * g * t * t;
  const Vec3 v_exact = x.v_w_mps + g * t;
  EXPECT_LT((y.head<3>() - p_exact).norm(), 1e-6);
  EXPECT_LT((y.segment<3>(3) - v_exact).norm(), 1e-6);
}

TEST(QuadrotorDynamics, FreeFallWithDragAndWindMatchesClosedForm) {
  QuadrotorParams p;
  p.linear_drag_Ns_per_m = Vec3(0.2, 0.3, 0.4);
  const Vec3 wind(4.0, -2.0, 0.0);
  QuadState x;
  x.v_w_mps = Vec3(1.0, 1.0, 0.0);
  const double t = 3.0;
  IntegratorOptions tight;
  tight.rel_tol = 1e-10;
  tight.abs_tol = 1e-10;
  const Eigen::VectorXd y = integrateOpenLoop(p, x, Wrench{}, wind, t, tight);
  // Per axis: v' = g_i - (d/m)(v - w)  =>  v(t) = v_inf + (v0 - v_inf) e^{-k t}, k = d/m, v_inf = w + g_i/k.
  for (int i = 0; i < 3; ++i) {
    const double k = p.linear_drag_Ns_per_m[i] / p.mass_kg;
    const double gi = i == 2 ? -p.gravity_mps2 : 0.0;
    const double v_inf = wind[i] + gi / k;
    const double v0 = x.v_w_mps[i];
    const double v = v_inf + (v0 - v_inf) * std::exp(-k * t);
    const double pos = x.p_w_m[i] + v_inf * t + (v0 - v_inf) * (1.0 - std::exp(-k * t)) / k;
    EXPECT_NEAR(y(3 + i), v, 1e-6) << "axis " << i;
    EXPECT_NEAR(y(i), pos, 1e-6) << "axis " << i;
  }
}

TEST(QuadrotorDynamics, TorqueFreeRotationPreservesQuaternionNormEnergyAndMomentum) {
  const QuadrotorParams p;
  QuadState x;
  x.q_wb = quaternionFromEuler(Vec3(0.3, -0.2, 0.5));
  x.omega_b_radps = Vec3(2.0, -1.0, 3.0);
  Wrench w;
  w.thrust_N = p.hoverThrustN();
  IntegratorOptions tight;
  tight.rel_tol = 1e-10;
  tight.abs_tol = 1e-12;
  // No projection here: the raw integrator must keep |q| = 1 (q' = q (x) [0, w] is norm-preserving).
  const Eigen::VectorXd y = integrateOpenLoop(p, x, w, Vec3::Zero(), 10.0, tight);
  const QuadState xe = QuadState::fromVector(y);
  EXPECT_NEAR(xe.q_wb.coeffs().norm(), 1.0, 1e-7);
  const Vec3& J = p.inertia_kgm2;
  const double e0 = x.omega_b_radps.dot(J.cwiseProduct(x.omega_b_radps));
  const double e1 = xe.omega_b_radps.dot(J.cwiseProduct(xe.omega_b_radps));
  EXPECT_NEAR(e1, e0, 1e-6 * e0);
  const Vec3 L0 = x.q_wb * J.cwiseProduct(x.omega_b_radps);
  const Vec3 L1 = xe.q_wb.normalized() * J.cwiseProduct(xe.omega_b_radps);
  EXPECT_LT((L1 - L0).norm(), 1e-6 * L0.norm());
}

TEST(QuadrotorDynamics, DerivativeMatchesFiniteDifferenceOfRotation) {
  // The quaternion rate must be consistent with rotating by omega for a short time.
  const QuadrotorParams p;
  QuadState x;
  x.q_wb = quaternionFromEuler(Vec3(0.1, 0.4, -0.7));
  x.omega_b_radps = Vec3(0.5, -0.3, 0.8);
  const QuadState::Vector dx = quadrotorDerivative(p, x.toVector(), Wrench{});
  const double h = 1e-6;
  const Eigen::Quaterniond q_plus =
      x.q_wb * Eigen::Quaterniond(Eigen::AngleAxisd(h * x.omega_b_radps.norm(), x.omega_b_radps.normalized()));
  const Eigen::Vector4d fd((q_plus.w() - x.q_wb.w()) / h, (q_plus.x() - x.q_wb.x()) / h, (q_plus.y() - x.q_wb.y()) / h,
                           (q_plus.z() - x.q_wb.z()) / h);
  EXPECT_LT((fd - dx.segment<4>(6)).norm(), 1e-5);
}

TEST(QuadrotorDynamics, ThrustTiltsWithPitchAndRollLikeEq9) {
  const QuadrotorParams p;
  QuadState x;
  Wrench w;
  w.thrust_N = p.hoverThrustN();
  x.q_wb = quaternionFromEuler(Vec3(0.0, 0.2, 0.0));  // +pitch -> +x acceleration
  EXPECT_GT(quadrotorDerivative(p, x.toVector(), w)(3), 0.0);
  x.q_wb = quaternionFromEuler(Vec3(0.2, 0.0, 0.0));  // +roll -> -y acceleration
  EXPECT_LT(quadrotorDerivative(p, x.toVector(), w)(4), 0.0);
}

TEST(QuadrotorDynamics, AllocationMomentsHaveTheDocumentedSigns) {
  const QuadrotorParams p;
  const double f = 2.0;
  // More thrust on the left rotors (0, 1) -> positive roll moment (+x).
  EXPECT_GT(wrenchFromRotorThrusts(p, Vec4(f + 0.1, f + 0.1, f, f)).moment_b_Nm.x(), 0.0);
  // More thrust on the rear rotors (1, 2) -> positive pitch moment (+y, nose down in FLU).
  EXPECT_GT(wrenchFromRotorThrusts(p, Vec4(f, f + 0.1, f + 0.1, f)).moment_b_Nm.y(), 0.0);
  // More thrust on the clockwise rotors (0, 2) -> positive yaw moment.
  EXPECT_GT(wrenchFromRotorThrusts(p, Vec4(f + 0.1, f, f + 0.1, f)).moment_b_Nm.z(), 0.0);
}

TEST(StateConversions, EulerQuaternionRoundTrip) {
  for (double roll : {-1.2, -0.3, 0.0, 0.7})
    for (double pitch : {-1.3, -0.4, 0.0, 0.9})
      for (double yaw : {-3.0, -1.0, 0.0, 2.5, 3.1}) {
        const Vec3 e(roll, pitch, yaw);
        const Vec3 back = eulerFromQuaternion(quaternionFromEuler(e));
        EXPECT_LT((back - e).norm(), 1e-12) << e.transpose();
      }
}

TEST(StateConversions, QStateRoundTrip) {
  QState q;
  q.p_w_m = Vec3(1, 2, 3);
  q.v_w_mps = Vec3(-1, 0.5, 0.2);
  q.euler_rad = Vec3(0.1, -0.2, 2.0);
  q.omega_b_radps = Vec3(0.3, 0.2, 0.1);
  const QState back = toQState(toQuadState(q));
  EXPECT_LT((back.euler_rad - q.euler_rad).norm(), 1e-12);
  EXPECT_EQ(back.p_w_m, q.p_w_m);
  EXPECT_EQ(back.v_w_mps, q.v_w_mps);
  EXPECT_EQ(back.omega_b_radps, q.omega_b_radps);
  const QuadState x = toQuadState(q);
  EXPECT_EQ(QuadState::fromVector(x.toVector()).toVector(), x.toVector());
}

TEST(StateConversions, FlatnessGivesThrustAlongAccelerationPlusGravity) {
  FlatState t;
  t.a_w_mps2 = Vec3(3.0, -2.0, 1.0);
  t.yaw_rad = 0.8;
  t.yaw_rate_radps = 0.4;
  const double g = 9.81;
  const QState q = qStateFromFlatState(t, g);
  const Eigen::Quaterniond R = quaternionFromEuler(q.euler_rad);
  const Vec3 z_b = R * Vec3::UnitZ();
  const Vec3 expected = (t.a_w_mps2 + g * Vec3::UnitZ()).normalized();
  EXPECT_LT((z_b - expected).norm(), 1e-12);
  // The heading (body x projected on the ground) is the desired yaw.
  const Vec3 x_b = R * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), t.yaw_rad, 1e-12);
  // Back to eq. 5: yaw and yaw rate survive.
  const FlatState back = flatStateFromQuadState(toQuadState(q), t.a_w_mps2);
  EXPECT_NEAR(back.yaw_rad, t.yaw_rad, 1e-12);
  EXPECT_NEAR(back.yaw_rate_radps, t.yaw_rate_radps, 1e-12);
}

TEST(StateConversions, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-12);
  EXPECT_NEAR(tiltAngle(quaternionFromEuler(Vec3(0.0, 0.3, 1.0))), 0.3, 1e-12);
}

}  // namespace
}  // namespace torrt
