#include "torrt/sim/simulator.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace torrt {

std::string toString(SimStatus s) {
  switch (s) {
    case SimStatus::Completed:
      return "completed";
    case SimStatus::Diverged:
      return "diverged";
    case SimStatus::IntegratorFailed:
      return "integrator_failed";
  }
  return "unknown";
}

void SimOptions::validate() const {
  if (!(controller_rate_hz > 0.0) || !std::isfinite(controller_rate_hz) || controller_rate_hz > 1e6)
    throw InvalidArgument("SimOptions: controller_rate_hz must be in (0, 1e6], got " +
                          std::to_string(controller_rate_hz));
  if (!(settle_time_s >= 0.0) || !std::isfinite(settle_time_s))
    throw InvalidArgument("SimOptions: settle_time_s must be >= 0, got " + std::to_string(settle_time_s));
  if (!(max_position_error_m > 0.0))
    throw InvalidArgument("SimOptions: max_position_error_m must be positive, got " +
                          std::to_string(max_position_error_m));
  if (!(max_tilt_rad > 0.0))
    throw InvalidArgument("SimOptions: max_tilt_rad must be positive, got " + std::to_string(max_tilt_rad));
  if (log_every_n_ticks < 1)
    throw InvalidArgument("SimOptions: log_every_n_ticks must be >= 1, got " + std::to_string(log_every_n_ticks));
  integrator.validate();
  disturbances.validate();
}

SimResult simulateFlight(const QuadrotorParams& plant, const ControllerOptions& controller_options,
                         const TrajectoryReference& reference, const SimOptions& options) {
  plant.validate();
  options.validate();
  const double t0 = reference.startTime();
  const double t_end = reference.endTime() + options.settle_time_s;
  if (!std::isfinite(t0) || !std::isfinite(t_end) || !(t_end >= t0))
    throw InvalidArgument("simulateFlight: reference time span is not finite");
  const double dt = 1.0 / options.controller_rate_hz;
  ControlLoop controller(mismatchedModel(plant, options.disturbances), controller_options, dt);
  // Ticks at t0 + k dt; the last one is at (or just past) t_end.
  const long n_ticks = std::max(1L, static_cast<long>(std::ceil((t_end - t0) / dt - 1e-9)));

  const FlatState start = reference.evaluate(t0);
  const Vec3 origin = start.p_w_m;  // integration frame = trajectory frame shifted by origin
  const bool motors = plant.motor_time_constant_s > 0.0;
  const int n = QuadState::kSize + (motors ? 4 : 0);
  const Mat4 A = plant.allocationMatrix();

  // Zero-order-hold inputs, read by the right-hand side.
  Vec4 rotor_cmd = Vec4::Constant(plant.hoverThrustN() / 4.0);
  // Wind is continuous: linear between its samples (every gust period, a whole number of ticks).
  Vec3 wind_a = Vec3::Zero(), wind_b = Vec3::Zero();
  double wind_t0 = t0, inv_dt_gust = 0.0;
  const double inv_tau = motors ? 1.0 / plant.motor_time_constant_s : 0.0;
  auto rhs = [&](double t_s, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
    const double s = std::clamp((t_s - wind_t0) * inv_dt_gust, 0.0, 1.0);
    const Vec3 wind = wind_a + s * (wind_b - wind_a);
    const QuadState::Vector x = y.head<QuadState::kSize>();
    const Vec4 f = motors ? Vec4(y.tail<4>()) : rotor_cmd;
    const Vec4 u = A * f;
    Wrench w;
    w.thrust_N = u(0);
    w.moment_b_Nm = u.tail<3>();
    ydot.resize(n);
    ydot.head<QuadState::kSize>() = quadrotorDerivative(plant, x, w, wind);
    if (motors) ydot.tail<4>() = (rotor_cmd - f) * inv_tau;
    return x.allFinite();
  };
  OdeIntegrator integrator(n, rhs, options.integrator);

  // Initial state: at the first point with its velocity, attitude by flatness (eq. 5 -> 7 -> 6).
  QuadState x0 = toQuadState(qStateFromFlatState(start, plant.gravity_mps2));
  x0.p_w_m.setZero();
  x0.omega_b_radps.setZero();
  Eigen::VectorXd y(n);
  y.head<QuadState::kSize>() = x0.toVector();
  if (motors) y.tail<4>() = rotor_cmd;

  const long ticks_per_gust =
      std::max(1L, static_cast<long>(std::lround(options.disturbances.gust_sample_period_s / dt)));
  GustModel gusts(options.disturbances, static_cast<double>(ticks_per_gust) * dt);
  wind_b = gusts.next();
  inv_dt_gust = 1.0 / (static_cast<double>(ticks_per_gust) * dt);
  StateNoise noise(options.disturbances);
  const bool noisy = options.disturbances.position_noise_m > 0.0 || options.disturbances.velocity_noise_mps > 0.0 ||
                     options.disturbances.attitude_noise_rad > 0.0 || options.disturbances.rate_noise_radps > 0.0;
  const Vec3 p_goal = reference.evaluate(reference.endTime()).p_w_m;

  SimResult result;
  result.log.reserve(static_cast<std::size_t>(n_ticks / options.log_every_n_ticks + 2));
  FlightMetrics& m = result.metrics;
  double sum_sq = 0.0;

  for (long k = 0; k <= n_ticks; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    QuadState x_local = QuadState::fromVector(y.head<QuadState::kSize>());
    QuadState x = x_local;
    x.p_w_m += origin;
    const FlatState desired = reference.evaluate(t);
    result.time_reached_s = t;

    // Health and metrics on the true state.
    const double err = (x.p_w_m - desired.p_w_m).norm();
    const double tilt = tiltAngle(x_local.q_wb);
    if (!x_local.allFinite() || !std::isfinite(err)) {
      result.status = SimStatus::Diverged;
      result.message = "non-finite state at t = " + std::to_string(t) + " s";
      break;
    }
    ++m.ticks;
    sum_sq += err * err;
    m.max_position_error_m = std::max(m.max_position_error_m, err);
    m.max_tilt_rad = std::max(m.max_tilt_rad, tilt);
    m.max_speed_mps = std::max(m.max_speed_mps, x.v_w_mps.norm());
    m.final_position_error_m = (x.p_w_m - p_goal).norm();
    if (err > options.max_position_error_m) {
      result.status = SimStatus::Diverged;
      std::ostringstream os;
      os << "position error " << err << " m exceeds max_position_error_m " << options.max_position_error_m
         << " at t = " << t << " s";
      result.message = os.str();
      break;
    }
    if (tilt > options.max_tilt_rad) {
      result.status = SimStatus::Diverged;
      std::ostringstream os;
      os << "tilt " << tilt << " rad exceeds max_tilt_rad " << options.max_tilt_rad << " at t = " << t << " s";
      result.message = os.str();
      break;
    }

    // Controller tick on what the sensors report, in the integration frame.
    FlatState desired_local = desired;
    desired_local.p_w_m -= origin;
    const QuadState measured = noisy ? noise.apply(x_local) : x_local;
    const ControlOutput u = controller.tick(measured, desired_local);
    if (u.saturated) ++m.saturated_ticks;
    m.max_thrust_N = std::max(m.max_thrust_N, u.wrench_cmd.thrust_N);
    const Vec4 rotor_actual = motors ? Vec4(y.tail<4>()) : u.rotor_thrusts_N;
    m.max_rotor_thrust_N = std::max(m.max_rotor_thrust_N, rotor_actual.maxCoeff());
    rotor_cmd = u.rotor_thrusts_N;
    if (k % ticks_per_gust == 0) {
      wind_a = wind_b;        // the wind sample at t
      wind_b = gusts.next();  // the one a gust period later
      wind_t0 = t;
    }
    const Vec3 wind_now = wind_a + std::clamp((t - wind_t0) * inv_dt_gust, 0.0, 1.0) * (wind_b - wind_a);

    if (k % options.log_every_n_ticks == 0 || k == n_ticks) {
      FlightSample s;
      s.t_s = t;
      s.state = x;
      s.desired = desired;
      s.euler_des_rad = u.euler_des_rad;
      s.wrench_cmd = u.wrench_cmd;
      s.rotor_cmd_N = u.rotor_thrusts_N;
      s.rotor_thrust_N = rotor_actual;
      s.wind_w_mps = wind_now;
      result.log.push_back(s);
    }
    if (k == n_ticks) break;

    // Zero-order hold: the input is constant until the next tick. CVODE is initialised at the
    // first tick, and again at every tick only with restart_each_tick.
    if (k == 0 || options.restart_each_tick) integrator.reset(t, y);
    const double t_next = t0 + static_cast<double>(k + 1) * dt;
    if (!integrator.advance(t_next, y)) {
      result.status = SimStatus::IntegratorFailed;
      result.time_reached_s = integrator.time();
      result.message = integrator.lastError();
      break;
    }
    // Projection: keep the quaternion on the unit sphere (only on a restart: without one the
    // integrator's history must stay consistent with its state).
    if (options.restart_each_tick) {
      const double qn = y.segment<4>(6).norm();
      if (qn > 0.0 && std::isfinite(qn)) y.segment<4>(6) /= qn;
    }
  }

  m.rms_position_error_m = m.ticks > 0 ? std::sqrt(sum_sq / static_cast<double>(m.ticks)) : 0.0;
  result.integrator_steps = integrator.steps();
  result.rhs_evaluations = integrator.rhsEvaluations();
  if (result.status == SimStatus::Completed) {
    std::ostringstream os;
    os << "flew " << (result.time_reached_s - t0) << " s, final position error " << m.final_position_error_m << " m";
    result.message = os.str();
  }
  return result;
}

}  // namespace torrt
