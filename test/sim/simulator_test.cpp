// Closed-loop simulation: equilibrium, step response, agreement with an independent RK4
// integration, tracking, disturbances, determinism and failure statuses.
#include "torrt/core/error.hpp"
#include "torrt/sim/simulator.hpp"
#include "torrt/smoothing/min_snap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <tuple>

namespace torrt {
namespace {

FunctionTrajectory hoverAt(const Vec3& p, double duration_s, double yaw = 0.0) {
  return FunctionTrajectory(
      [p, yaw](double) {
        FlatState s;
        s.p_w_m = p;
        s.yaw_rad = yaw;
        return s;
      },
      0.0, duration_s);
}

/// A horizontal circle of radius r at speed v, entered and left smoothly: the angular rate
/// follows a quintic smoothstep from 0 to v / r over t_ramp, stays constant, and ramps back to 0
/// at the end, so the reference is C2 everywhere and ends at rest.
FunctionTrajectory circle(double r_m, double v_mps, double duration_s, double t_ramp_s = 3.0) {
  const double w = v_mps / r_m;
  const double T = duration_s;
  // S(s): rate profile on [0, 1]; Si: its integral; Sd: its derivative.
  const auto S = [](double s) { return 6 * std::pow(s, 5) - 15 * std::pow(s, 4) + 10 * std::pow(s, 3); };
  const auto Si = [](double s) { return std::pow(s, 6) - 3 * std::pow(s, 5) + 2.5 * std::pow(s, 4); };
  const auto Sd = [](double s) { return 30 * std::pow(s, 4) - 60 * std::pow(s, 3) + 30 * s * s; };
  return FunctionTrajectory(
      [=](double t) {
        double th = 0, thd = 0, thdd = 0;
        if (t < t_ramp_s) {
          const double s = t / t_ramp_s;
          th = w * t_ramp_s * Si(s);
          thd = w * S(s);
          thdd = w * Sd(s) / t_ramp_s;
        } else if (t > T - t_ramp_s) {
          const double s = (T - t) / t_ramp_s;
          th = w * (T - t_ramp_s) - w * t_ramp_s * Si(s);
          thd = w * S(s);
          thdd = -w * Sd(s) / t_ramp_s;
        } else {
          th = w * t_ramp_s * 0.5 + w * (t - t_ramp_s);
          thd = w;
        }
        FlatState s;
        s.p_w_m = Vec3(r_m * std::cos(th) - r_m, r_m * std::sin(th), 10.0);
        s.v_w_mps = Vec3(-r_m * std::sin(th) * thd, r_m * std::cos(th) * thd, 0.0);
        s.a_w_mps2 = Vec3(-r_m * std::cos(th) * thd * thd - r_m * std::sin(th) * thdd,
                          -r_m * std::sin(th) * thd * thd + r_m * std::cos(th) * thdd, 0.0);
        s.yaw_rad = wrapAngle(th + kPi / 2);  // face along the velocity
        s.yaw_rate_radps = thd;
        return s;
      },
      0.0, duration_s);
}

TEST(Simulator, HoverIsAnEquilibrium) {
  const QuadrotorParams plant;
  SimOptions opts;
  const auto ref = hoverAt(Vec3(5.0, -3.0, 20.0), 10.0, 0.7);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_EQ(r.status, SimStatus::Completed) << r.message;
  EXPECT_LT(r.metrics.max_position_error_m, 1e-6);
  EXPECT_LT(r.metrics.max_tilt_rad, 1e-6);
  EXPECT_NEAR(r.log.back().state.p_w_m.z(), 20.0, 1e-6);
  EXPECT_NEAR(r.log.back().t_s, 12.0, 1e-9);  // 10 s + 2 s settle
}

TEST(Simulator, HoverInUtmCoordinatesDoesNotDrift) {
  // Large coordinates: the integration frame is shifted, so tolerances stay meaningful.
  const QuadrotorParams plant;
  const auto ref = hoverAt(Vec3(484000.0, 5400000.0, 120.0), 5.0);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.max_position_error_m, 1e-6);
}

TEST(Simulator, PositionStepSettles) {
  const QuadrotorParams plant;
  // Start at the origin, then the set point jumps 2 m in x and 1 m in z at t = 0+.
  FunctionTrajectory ref(
      [](double t) {
        FlatState s;
        s.p_w_m = t > 0.0 ? Vec3(2.0, 0.0, 11.0) : Vec3(0.0, 0.0, 10.0);
        return s;
      },
      0.0, 4.0);
  SimOptions opts;
  opts.settle_time_s = 1.0;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_TRUE(r.ok()) << r.message;
  // Settled within 2 cm after 5 s, no more than 15 % overshoot in x.
  EXPECT_LT(r.metrics.final_position_error_m, 0.02);
  double max_x = 0.0;
  for (const auto& s : r.log) max_x = std::max(max_x, s.state.p_w_m.x());
  EXPECT_LT(max_x, 2.0 * 1.15);
  EXPECT_GT(max_x, 1.9);
}

// ---- CVODE versus an independent fixed-step RK4 ----------------------------------------------

/// Closed loop integrated with classical RK4 at a fine fixed step, the same controller at the
/// same rate and zero-order hold: the reference the CVODE simulation must agree with.
std::vector<QuadState> rk4ClosedLoop(const QuadrotorParams& plant, const ControllerOptions& copts,
                                     const TrajectoryReference& ref, double rate_hz, double t_end, int substeps) {
  const double dt = 1.0 / rate_hz;
  ControlLoop ctl(plant, copts, dt);
  const double h = dt / substeps;
  const Vec3 origin = ref.evaluate(0.0).p_w_m;
  // Same initial state as the simulator: at the first point, attitude by flatness.
  QuadState x0 = toQuadState(qStateFromFlatState(ref.evaluate(0.0), plant.gravity_mps2));
  x0.p_w_m.setZero();
  x0.omega_b_radps.setZero();
  QuadState::Vector y = x0.toVector();
  std::vector<QuadState> out;
  const long n = static_cast<long>(std::lround(t_end / dt));
  for (long k = 0; k <= n; ++k) {
    QuadState x = QuadState::fromVector(y);
    QuadState xw = x;
    xw.p_w_m += origin;
    out.push_back(xw);
    if (k == n) break;
    FlatState d = ref.evaluate(static_cast<double>(k) * dt);
    d.p_w_m -= origin;
    const Wrench w = wrenchFromRotorThrusts(plant, ctl.tick(x, d).rotor_thrusts_N);
    for (int i = 0; i < substeps; ++i) {
      const QuadState::Vector k1 = quadrotorDerivative(plant, y, w);
      const QuadState::Vector k2 = quadrotorDerivative(plant, y + 0.5 * h * k1, w);
      const QuadState::Vector k3 = quadrotorDerivative(plant, y + 0.5 * h * k2, w);
      const QuadState::Vector k4 = quadrotorDerivative(plant, y + h * k3, w);
      y += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    y.segment<4>(6).normalize();
  }
  return out;
}

class CvodeVersusRk4 : public ::testing::TestWithParam<std::tuple<IntegratorMethod, bool>> {};

TEST_P(CvodeVersusRk4, AgreeOnAnAggressiveManoeuvre) {
  const QuadrotorParams plant;
  const auto ref = circle(4.0, 4.0, 5.0, 1.5);
  SimOptions opts;
  opts.settle_time_s = 0.0;
  opts.integrator.method = std::get<0>(GetParam());
  opts.restart_each_tick = std::get<1>(GetParam());
  opts.integrator.rel_tol = 1e-9;
  opts.integrator.abs_tol = 1e-10;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto rk = rk4ClosedLoop(plant, ControllerOptions{}, ref, opts.controller_rate_hz, 5.0, 8);
  ASSERT_EQ(rk.size(), r.log.size());
  double max_dp = 0.0, max_dq = 0.0;
  for (std::size_t i = 0; i < rk.size(); ++i) {
    max_dp = std::max(max_dp, (rk[i].p_w_m - r.log[i].state.p_w_m).norm());
    max_dq = std::max(max_dq, rk[i].q_wb.angularDistance(r.log[i].state.q_wb));
  }
  EXPECT_LT(max_dp, 1e-5);
  EXPECT_LT(max_dq, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(MethodsAndRestarts, CvodeVersusRk4,
                         ::testing::Combine(::testing::Values(IntegratorMethod::Adams, IntegratorMethod::Bdf),
                                            ::testing::Bool()));

TEST(Simulator, DefaultTolerancesStayCloseToTheRk4Reference) {
  // The defaults (rel_tol 1e-6, no restarts) on the same manoeuvre: millimetre agreement.
  const QuadrotorParams plant;
  const auto ref = circle(4.0, 4.0, 5.0, 1.5);
  SimOptions opts;
  opts.settle_time_s = 0.0;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto rk = rk4ClosedLoop(plant, ControllerOptions{}, ref, opts.controller_rate_hz, 5.0, 8);
  ASSERT_EQ(rk.size(), r.log.size());
  double max_dp = 0.0;
  for (std::size_t i = 0; i < rk.size(); ++i) max_dp = std::max(max_dp, (rk[i].p_w_m - r.log[i].state.p_w_m).norm());
  EXPECT_LT(max_dp, 1e-3);
}

// ---- tracking ------------------------------------------------------------------------------

TEST(Simulator, TracksAFiveMetrePerSecondCircle) {
  const QuadrotorParams plant;
  const auto ref = circle(8.0, 5.0, 20.0);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.rms_position_error_m, 0.10);
  EXPECT_LT(r.metrics.max_position_error_m, 0.30);
  EXPECT_GT(r.metrics.max_speed_mps, 4.8);
  // Without per-tick projection (the default keeps CVODE's history) the quaternion norm must
  // still stay at 1 within the tolerances.
  double worst = 0.0;
  for (const auto& s : r.log) worst = std::max(worst, std::abs(s.state.q_wb.coeffs().norm() - 1.0));
  EXPECT_LT(worst, 1e-5);
}

TEST(Simulator, PaperExactControllerStillTracksAGentleCircle) {
  // The verbatim eqs. 8-11 (small-angle eq. 9, untilted eq. 10): good at low speed.
  const QuadrotorParams plant;
  ControllerOptions copts;
  copts.paper_exact = true;
  const auto ref = circle(8.0, 2.0, 20.0);
  const SimResult r = simulateFlight(plant, copts, ref, {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.rms_position_error_m, 0.15);
  EXPECT_LT(r.metrics.final_position_error_m, 0.05);
}

TEST(Simulator, TracksAMinSnapTrajectory) {
  const Path waypoints{Vec3(0, 0, 10), Vec3(10, 0, 12), Vec3(10, 10, 12), Vec3(0, 10, 10), Vec3(0, 0, 10)};
  const Trajectory traj = minSnapFixedTime(waypoints, {3.5, 3.5, 3.5, 3.5});
  const PolynomialReference ref(traj);
  const SimResult r = simulateFlight(QuadrotorParams{}, ControllerOptions{}, ref, {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.metrics.max_speed_mps, 3.0);
  EXPECT_LT(r.metrics.rms_position_error_m, 0.10);
  EXPECT_LT(r.metrics.max_position_error_m, 0.30);
  EXPECT_LT(r.metrics.final_position_error_m, 0.05);
}

TEST(Simulator, MotorDynamicsStillTrack) {
  QuadrotorParams plant;
  plant.motor_time_constant_s = 0.02;
  const auto ref = circle(8.0, 3.0, 15.0);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.rms_position_error_m, 0.2);
  EXPECT_LT(r.metrics.final_position_error_m, 0.05);
}

// ---- disturbances --------------------------------------------------------------------------

TEST(Simulator, WindAndGustsStillArrive) {
  const QuadrotorParams plant;
  const auto ref = circle(8.0, 4.0, 15.0);
  SimOptions opts;
  opts.disturbances.wind_w_mps = Vec3(5.0, 0.0, 0.0);
  opts.disturbances.gust_intensity_mps = 2.0;
  opts.disturbances.seed = 7;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.final_position_error_m, 0.5);
  EXPECT_GT(r.metrics.rms_position_error_m, 1e-3);  // the wind did something
}

/// Mean position error over the last `window_s` of a hover in steady wind.
Vec3 steadyHoverOffset(const ControllerOptions& c, const Vec3& wind, double mass_ratio = 1.0) {
  const Vec3 p(3.0, -2.0, 15.0);
  SimOptions opts;
  opts.settle_time_s = 0.0;
  opts.disturbances.wind_w_mps = wind;
  opts.disturbances.controller_mass_ratio = mass_ratio;
  const SimResult r = simulateFlight(QuadrotorParams{}, c, hoverAt(p, 12.0), opts);
  EXPECT_TRUE(r.ok()) << r.message;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (const auto& s : r.log)
    if (s.t_s > 9.0) sum += s.state.p_w_m - p, ++n;
  return sum / std::max(1, n);
}

TEST(Simulator, TheDisturbanceObserverRemovesTheSteadyWindOffset) {
  // Steady wind is a constant force the PD law can only balance with an offset (F_drag / K_p);
  // the observer's integral action takes it out. The PD offset is the check that the wind acts.
  const Vec3 wind(5.0, -3.0, 0.0);
  ControllerOptions pd;
  pd.observer_bandwidth_radps = 0.0;
  const Vec3 pd_offset = steadyHoverOffset(pd, wind);
  const Vec3 dob_offset = steadyHoverOffset(ControllerOptions{}, wind);
  EXPECT_GT(pd_offset.head<2>().norm(), 0.03) << pd_offset.transpose();
  EXPECT_LT(dob_offset.norm(), 1e-3) << dob_offset.transpose();
  // The paper's controller has no observer: it keeps the offset.
  ControllerOptions paper;
  paper.paper_exact = true;
  EXPECT_GT(steadyHoverOffset(paper, wind).head<2>().norm(), 0.03);
}

TEST(Simulator, TheDisturbanceObserverRemovesAMassErrorOffset) {
  // The controller believes the vehicle 15 % lighter: the PD law sags, the observer does not.
  ControllerOptions pd;
  pd.observer_bandwidth_radps = 0.0;
  EXPECT_LT(steadyHoverOffset(pd, Vec3::Zero(), 0.85).z(), -0.1);
  EXPECT_LT(std::abs(steadyHoverOffset(ControllerOptions{}, Vec3::Zero(), 0.85).z()), 1e-3);
}

TEST(DisturbanceObserver, EstimatesAConstantAccelerationAndHoldsItsBound) {
  // An independent plant in closed form: hovering thrust plus an unexplained 0.8 m/s^2 push in x.
  const QuadrotorParams model;
  const double dt = 0.002;
  Wrench hover;
  hover.thrust_N = model.mass_kg * model.gravity_mps2;
  const Vec3 push(0.8, 0.0, 0.0);
  for (const double bound : {5.0, 0.5}) {
    DisturbanceObserver obs(model, 12.0, bound);
    QuadState prev, x;
    obs.update(prev, hover, x, dt);
    for (int k = 0; k < 1500; ++k) {  // 3 s
      prev = x;
      x.v_w_mps += dt * (push - model.linear_drag_Ns_per_m.cwiseProduct(x.v_w_mps) / model.mass_kg);
      obs.update(prev, hover, x, dt);
    }
    if (bound > 1.0) {
      EXPECT_LT((obs.estimate() - push).norm(), 2e-3) << obs.estimate().transpose();
      EXPECT_FALSE(obs.limited());
    } else {
      EXPECT_NEAR(obs.estimate().norm(), bound, 1e-12);  // anti-windup: held at the bound
      EXPECT_TRUE(obs.limited());
    }
  }
}

TEST(Simulator, ModelMismatchAndNoiseStillArrive) {
  const QuadrotorParams plant;
  const auto ref = circle(8.0, 3.0, 15.0);
  SimOptions opts;
  opts.disturbances.controller_mass_ratio = 0.85;
  opts.disturbances.controller_inertia_ratio = 1.3;
  opts.disturbances.position_noise_m = 0.02;
  opts.disturbances.velocity_noise_mps = 0.05;
  opts.disturbances.attitude_noise_rad = 0.005;
  opts.disturbances.rate_noise_radps = 0.02;
  opts.disturbances.seed = 3;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.metrics.final_position_error_m, 0.5);
  EXPECT_LT(r.metrics.max_position_error_m, 1.0);
}

TEST(Simulator, SameSeedSameFlightOtherSeedOtherFlight) {
  const QuadrotorParams plant;
  const auto ref = circle(8.0, 4.0, 6.0);
  SimOptions opts;
  opts.disturbances.wind_w_mps = Vec3(2.0, 1.0, 0.0);
  opts.disturbances.gust_intensity_mps = 1.5;
  opts.disturbances.position_noise_m = 0.01;
  opts.disturbances.seed = 42;
  const SimResult a = simulateFlight(plant, ControllerOptions{}, ref, opts);
  const SimResult b = simulateFlight(plant, ControllerOptions{}, ref, opts);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    ASSERT_EQ(a.log[i].state.toVector(), b.log[i].state.toVector()) << "tick " << i;
    ASSERT_EQ(a.log[i].wind_w_mps, b.log[i].wind_w_mps);
  }
  opts.disturbances.seed = 43;
  const SimResult c = simulateFlight(plant, ControllerOptions{}, ref, opts);
  EXPECT_NE(a.log.back().state.p_w_m, c.log.back().state.p_w_m);
}

TEST(GustModel, StationaryStatisticsMatchTheIntensity) {
  DisturbanceOptions d;
  d.gust_intensity_mps = 2.0;
  d.gust_time_constant_s = 0.5;
  d.seed = 11;
  GustModel g(d, 0.01);
  double sum = 0, sum_sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = g.next().x();
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  EXPECT_NEAR(sd, 2.0, 0.15);
}

// ---- failures are statuses -----------------------------------------------------------------

TEST(Simulator, CvodeFailureIsAStatusWithCvodesMessage) {
  const QuadrotorParams plant;
  const auto ref = circle(8.0, 4.0, 3.0);
  SimOptions opts;
  opts.integrator.rel_tol = 1e-15;  // absurd: CVODE cannot meet it within one step per tick
  opts.integrator.abs_tol = 1e-300;
  opts.integrator.max_steps = 2;
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, opts);
  EXPECT_EQ(r.status, SimStatus::IntegratorFailed);
  EXPECT_NE(r.message.find("CV_"), std::string::npos) << r.message;
  EXPECT_LT(r.time_reached_s, 3.0);
}

TEST(Simulator, NanInTheModelIsAStatusNotACrash) {
  QuadrotorParams plant;
  const auto ref = hoverAt(Vec3(0, 0, 10), 2.0);
  SimOptions opts;
  opts.disturbances.wind_w_mps = Vec3(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(simulateFlight(plant, ControllerOptions{}, ref, opts), InvalidArgument);  // caught by validate()
  // A NaN the validation cannot see: a reference that becomes NaN mid-flight.
  FunctionTrajectory bad(
      [](double t) {
        FlatState s;
        s.p_w_m = Vec3(0, 0, 10);
        if (t > 1.0) s.a_w_mps2.x() = std::nan("");
        return s;
      },
      0.0, 2.0);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, bad, {});
  EXPECT_NE(r.status, SimStatus::Completed);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LT(r.time_reached_s, 1.1);
}

TEST(Simulator, UnreachableReferenceDiverges) {
  const QuadrotorParams plant;
  FunctionTrajectory ref(
      [](double t) {
        FlatState s;
        s.p_w_m = Vec3(60.0 * t, 0.0, 10.0);  // 60 m/s: far beyond the vehicle
        s.v_w_mps = Vec3(60.0, 0.0, 0.0);
        return s;
      },
      0.0, 5.0);
  const SimResult r = simulateFlight(plant, ControllerOptions{}, ref, {});
  EXPECT_EQ(r.status, SimStatus::Diverged);
  EXPECT_NE(r.message.find("position error"), std::string::npos) << r.message;
}

TEST(SimOptions, ValidateNamesTheField) {
  SimOptions o;
  o.controller_rate_hz = -5.0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("controller_rate_hz"), std::string::npos);
  }
}

}  // namespace
}  // namespace torrt
