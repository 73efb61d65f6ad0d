// The controller implements eqs. 8-11 exactly (paper_exact), and its additions behave.
#include "torrt/control/controller.hpp"
#include "torrt/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

TEST(Controller, PaperExactModeIsEquations8To11) {
  QuadrotorParams model;
  ControllerOptions o;
  o.paper_exact = true;
  o.max_tilt_rad = 1.4;  // keep saturation out of the way
  const Controller c(model, o);
  QuadState x;
  x.p_w_m = Vec3(1.0, 2.0, 9.5);
  x.v_w_mps = Vec3(0.2, -0.1, 0.05);
  x.q_wb = quaternionFromEuler(Vec3(0.02, -0.03, 0.4));
  x.omega_b_radps = Vec3(0.1, -0.2, 0.05);
  FlatState r;
  r.p_w_m = Vec3(1.3, 1.8, 10.0);
  r.v_w_mps = Vec3(0.5, 0.1, 0.0);
  r.a_w_mps2 = Vec3(0.3, -0.2, 0.1);
  r.yaw_rad = 0.5;
  r.yaw_rate_radps = 0.2;
  const ControlOutput u = c.compute(x, r);
  const ControllerGains& k = o.gains;
  const double g = model.gravity_mps2;
  // eq. 8
  const Vec3 a =
      r.a_w_mps2 + k.kv_pos_per_s.cwiseProduct(r.v_w_mps - x.v_w_mps) + k.kp_pos_per_s2.cwiseProduct(r.p_w_m - x.p_w_m);
  EXPECT_LT((u.a_cmd_w_mps2 - a).norm(), 1e-12);
  // eq. 9
  const double phi = (a.x() * std::sin(r.yaw_rad) - a.y() * std::cos(r.yaw_rad)) / g;
  const double theta = (a.x() * std::cos(r.yaw_rad) + a.y() * std::sin(r.yaw_rad)) / g;
  EXPECT_NEAR(u.euler_des_rad.x(), phi, 1e-12);
  EXPECT_NEAR(u.euler_des_rad.y(), theta, 1e-12);
  EXPECT_NEAR(u.euler_des_rad.z(), r.yaw_rad, 1e-12);
  // eq. 10
  EXPECT_NEAR(u.wrench_cmd.thrust_N, model.mass_kg * (g + a.z()), 1e-12);
  // eq. 11 with omega_des = (0, 0, psi_dot_des)
  const Vec3 el = eulerFromQuaternion(x.q_wb);
  const Vec3 el_des(phi, theta, r.yaw_rad);
  const Vec3 M =
      model.inertia_kgm2.cwiseProduct(k.kv_att_per_s.cwiseProduct(Vec3(0, 0, r.yaw_rate_radps) - x.omega_b_radps) +
                                      k.kp_att_per_s2.cwiseProduct(el_des - el));
  EXPECT_LT((u.wrench_cmd.moment_b_Nm - M).norm(), 1e-12);
  // (This deliberately large attitude error saturates the rotors; wrench_applied reports what
  // they can do, see MotorMixing tests.)
}

TEST(Controller, HoverCommandIsTheWeightAndNoMoment) {
  const QuadrotorParams model;
  for (bool exact : {false, true}) {
    ControllerOptions o;
    o.paper_exact = exact;
    const Controller c(model, o);
    QuadState x;
    x.p_w_m = Vec3(0, 0, 10);
    FlatState r;
    r.p_w_m = x.p_w_m;
    const ControlOutput u = c.compute(x, r);
    EXPECT_NEAR(u.wrench_cmd.thrust_N, model.hoverThrustN(), 1e-12);
    EXPECT_LT(u.wrench_cmd.moment_b_Nm.norm(), 1e-15);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(u.rotor_thrusts_N(i), model.hoverThrustN() / 4.0, 1e-12);
  }
}

TEST(Controller, ExactInversionPointsTheThrustAlongTheCommandedAcceleration) {
  const QuadrotorParams model;
  const Controller c(model, ControllerOptions{});
  QuadState x;  // level
  FlatState r;
  r.a_w_mps2 = Vec3(4.0, -3.0, 1.0);
  r.yaw_rad = 1.2;
  const ControlOutput u = c.compute(x, r);
  // At zero error and velocity the command is a_des plus zero drag feed-forward.
  const Vec3 t = (u.a_cmd_w_mps2 + model.gravity_mps2 * Vec3::UnitZ()).normalized();
  const Vec3 z_b = quaternionFromEuler(u.euler_des_rad) * Vec3::UnitZ();
  EXPECT_LT((z_b - t).norm(), 1e-12);
}

TEST(Controller, YawErrorWrapsTheShortWayRound) {
  const QuadrotorParams model;
  const Controller c(model, ControllerOptions{});
  QuadState x;
  x.q_wb = quaternionFromEuler(Vec3(0, 0, kPi - 0.1));
  FlatState r;
  r.yaw_rad = -kPi + 0.1;  // 0.2 rad ahead, across the +-pi seam
  const ControlOutput u = c.compute(x, r);
  EXPECT_GT(u.wrench_cmd.moment_b_Nm.z(), 0.0);
  EXPECT_NEAR(u.wrench_cmd.moment_b_Nm.z(), model.inertia_kgm2.z() * ControllerGains{}.kp_att_per_s2.z() * 0.2, 1e-9);
}

TEST(Controller, TiltAndThrustSaturate) {
  const QuadrotorParams model;
  ControllerOptions o;
  o.max_tilt_rad = 0.5;
  const Controller c(model, o);
  QuadState x;
  FlatState r;
  r.p_w_m = Vec3(100.0, 0.0, 0.0);  // absurd position error
  ControlOutput u = c.compute(x, r);
  EXPECT_TRUE(u.saturated);
  EXPECT_LE(std::hypot(u.euler_des_rad.x(), u.euler_des_rad.y()), 0.5 + 1e-12);
  EXPECT_LE(u.a_cmd_w_mps2.norm(), o.max_acceleration_mps2 + 1e-12);
  r.p_w_m = Vec3(0.0, 0.0, 100.0);
  u = c.compute(x, r);
  EXPECT_LE(u.wrench_cmd.thrust_N, 4.0 * model.rotorThrustMaxN() + 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_LE(u.rotor_thrusts_N(i), model.rotorThrustMaxN() + 1e-12);
  r.p_w_m = Vec3(0.0, 0.0, -100.0);  // the rotors cannot pull down: thrust stays at the minimum
  u = c.compute(x, r);
  EXPECT_GE(u.wrench_cmd.thrust_N, 4.0 * model.rotorThrustMinN() - 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_GE(u.rotor_thrusts_N(i), model.rotorThrustMinN() - 1e-12);
}

TEST(MotorMixing, InvertsTheAllocationWhenFeasible) {
  const QuadrotorParams p;
  Wrench w;
  w.thrust_N = 11.0;
  w.moment_b_Nm = Vec3(0.2, -0.1, 0.02);
  bool sat = true;
  const Vec4 f = mixRotorThrusts(p, w, &sat);
  EXPECT_FALSE(sat);
  const Wrench back = wrenchFromRotorThrusts(p, f);
  EXPECT_NEAR(back.thrust_N, w.thrust_N, 1e-12);
  EXPECT_LT((back.moment_b_Nm - w.moment_b_Nm).norm(), 1e-12);
}

TEST(MotorMixing, GivesUpYawBeforeRollPitchAndThrust) {
  const QuadrotorParams p;
  Wrench w;
  w.thrust_N = p.hoverThrustN();
  w.moment_b_Nm = Vec3(0.3, 0.0, 5.0);  // far more yaw than the rotors can give
  bool sat = false;
  const Vec4 f = mixRotorThrusts(p, w, &sat);
  EXPECT_TRUE(sat);
  const Wrench back = wrenchFromRotorThrusts(p, f);
  EXPECT_NEAR(back.thrust_N, w.thrust_N, 1e-9);
  EXPECT_NEAR(back.moment_b_Nm.x(), 0.3, 1e-9);
  EXPECT_GT(back.moment_b_Nm.z(), 0.0);  // as much yaw as fits, in the right direction
  EXPECT_LT(back.moment_b_Nm.z(), 5.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(f(i), p.rotorThrustMaxN() + 1e-12);
    EXPECT_GE(f(i), p.rotorThrustMinN() - 1e-12);
  }
}

TEST(ControllerOptions, ValidateNamesTheField) {
  ControllerOptions o;
  o.gains.kp_pos_per_s2.x() = 0.0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("kp_pos_per_s2"), std::string::npos);
  }
  ControllerOptions b;
  b.observer_bandwidth_radps = -1.0;
  EXPECT_THROW(b.validate(), InvalidArgument);
  b.observer_bandwidth_radps = 12.0;
  b.max_disturbance_mps2 = std::nan("");
  EXPECT_THROW(b.validate(), InvalidArgument);
}

TEST(Controller, TheDisturbanceEstimateIsSubtractedInEquation8ButNotInPaperMode) {
  const QuadrotorParams model;
  QuadState x;
  FlatState r;
  r.p_w_m = Vec3(0.5, 0.0, 0.0);
  const Vec3 d(0.4, -0.2, 0.1);
  ControllerOptions o;
  const Controller c(model, o);
  EXPECT_LT((c.compute(x, r, d).a_cmd_w_mps2 - (c.compute(x, r).a_cmd_w_mps2 - d)).norm(), 1e-12);
  o.paper_exact = true;
  const Controller p(model, o);
  EXPECT_EQ(p.compute(x, r, d).a_cmd_w_mps2, p.compute(x, r).a_cmd_w_mps2);
}

}  // namespace
}  // namespace torrt
