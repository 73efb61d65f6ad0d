#include "torrt/control/controller.hpp"

#include "torrt/core/error.hpp"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <cmath>
#include <string>

namespace torrt {

namespace {

void requirePositiveVec(const Vec3& v, const char* field) {
  for (int i = 0; i < 3; ++i)
    if (!(v[i] > 0.0) || !std::isfinite(v[i]))
      throw InvalidArgument(std::string("ControllerOptions: ") + field + " must be positive, got " +
                            std::to_string(v[i]));
}

}  // namespace

void ControllerOptions::validate() const {
  requirePositiveVec(gains.kp_pos_per_s2, "gains.kp_pos_per_s2");
  requirePositiveVec(gains.kv_pos_per_s, "gains.kv_pos_per_s");
  requirePositiveVec(gains.kp_att_per_s2, "gains.kp_att_per_s2");
  requirePositiveVec(gains.kv_att_per_s, "gains.kv_att_per_s");
  if (!(max_tilt_rad > 0.0 && max_tilt_rad < 1.5))
    throw InvalidArgument("ControllerOptions: max_tilt_rad must be in (0, 1.5), got " + std::to_string(max_tilt_rad));
  if (!(max_acceleration_mps2 > 0.0) || !std::isfinite(max_acceleration_mps2))
    throw InvalidArgument("ControllerOptions: max_acceleration_mps2 must be positive, got " +
                          std::to_string(max_acceleration_mps2));
  if (!(observer_bandwidth_radps >= 0.0 && observer_bandwidth_radps <= 200.0))
    throw InvalidArgument("ControllerOptions: observer_bandwidth_radps must be in [0, 200], got " +
                          std::to_string(observer_bandwidth_radps));
  if (!(max_disturbance_mps2 >= 0.0) || !std::isfinite(max_disturbance_mps2))
    throw InvalidArgument("ControllerOptions: max_disturbance_mps2 must be >= 0 and finite, got " +
                          std::to_string(max_disturbance_mps2));
}

Vec4 mixRotorThrusts(const QuadrotorParams& params, const Wrench& wrench, bool* saturated) {
  const Mat4 A_inv = params.allocationMatrix().inverse();
  const double f_min = params.rotorThrustMinN();
  const double f_max = params.rotorThrustMaxN();
  // Thrust + roll/pitch part first, then as much of the yaw part as fits.
  const Vec4 f_base = A_inv * Vec4(wrench.thrust_N, wrench.moment_b_Nm.x(), wrench.moment_b_Nm.y(), 0.0);
  const Vec4 f_yaw = A_inv * Vec4(0.0, 0.0, 0.0, wrench.moment_b_Nm.z());
  const Vec4 f_clip = f_base.cwiseMax(f_min).cwiseMin(f_max);
  bool sat = (f_clip - f_base).cwiseAbs().maxCoeff() > 1e-12;
  double scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double room = f_yaw(i) > 0.0 ? f_max - f_clip(i) : f_clip(i) - f_min;
    const double need = std::abs(f_yaw(i));
    if (need > room) scale = std::min(scale, std::max(0.0, room) / need);
  }
  if (scale < 1.0) sat = true;
  const Vec4 f = (f_clip + scale * f_yaw).cwiseMax(f_min).cwiseMin(f_max);
  if (saturated) *saturated = sat;
  return f;
}

Controller::Controller(const QuadrotorParams& model, const ControllerOptions& options)
    : model_(model), options_(options) {
  model_.validate();
  options_.validate();
  allocation_inverse_ = model_.allocationMatrix().inverse();
}

ControlOutput Controller::compute(const QuadState& x, const FlatState& ref, const Vec3& disturbance_w_mps2) const {
  const ControllerGains& k = options_.gains;
  const double g = model_.gravity_mps2;
  const double m = model_.mass_kg;
  ControlOutput out;

  // eq. 8: position PD with acceleration feed-forward.
  Vec3 a = ref.a_w_mps2 + k.kv_pos_per_s.cwiseProduct(ref.v_w_mps - x.v_w_mps) +
           k.kp_pos_per_s2.cwiseProduct(ref.p_w_m - x.p_w_m);
  if (!options_.paper_exact) {
    // Drag feed-forward: the model's drag at the vehicle's velocity (still air assumed).
    a += model_.linear_drag_Ns_per_m.cwiseProduct(x.v_w_mps) / m;
    // Integral action: cancel what the observer says the model misses.
    a -= disturbance_w_mps2;
  }
  if (a.norm() > options_.max_acceleration_mps2) {
    a *= options_.max_acceleration_mps2 / a.norm();
    out.saturated = true;
  }
  // The thrust can only push up: keep a_z above free fall (with a small margin).
  a.z() = std::max(a.z(), -0.8 * g);
  out.a_cmd_w_mps2 = a;

  // eq. 9: desired roll and pitch from the horizontal acceleration, yaw from the trajectory.
  const double psi = wrapAngle(ref.yaw_rad);
  const double s = std::sin(psi), c = std::cos(psi);
  double phi = 0.0, theta = 0.0;
  if (options_.paper_exact) {
    phi = (a.x() * s - a.y() * c) / g;
    theta = (a.x() * c + a.y() * s) / g;
  } else {
    // The same mapping without the small-angle approximation: R_z(psi)^T (a + g e_z) written as
    // Ry(theta) Rx(phi) e_z scaled.
    const double t_fwd = a.x() * c + a.y() * s;    // along the heading
    const double t_left = -a.x() * s + a.y() * c;  // to its left
    const double t_up = a.z() + g;
    theta = std::atan2(t_fwd, t_up);
    phi = std::atan2(-t_left, std::sqrt(t_fwd * t_fwd + t_up * t_up));
  }
  const double tilt = std::sqrt(phi * phi + theta * theta);
  if (tilt > options_.max_tilt_rad) {
    phi *= options_.max_tilt_rad / tilt;
    theta *= options_.max_tilt_rad / tilt;
    out.saturated = true;
  }
  out.euler_des_rad = Vec3(phi, theta, psi);

  // eq. 10: collective thrust (tilt-compensated unless paper_exact), then thrust saturation.
  double F = m * (g + a.z());
  if (!options_.paper_exact) {
    const Vec3 e = eulerFromQuaternion(x.q_wb);
    const double cos_tilt = std::max(0.3, std::cos(e.x()) * std::cos(e.y()));
    F /= cos_tilt;
  }
  const double F_min = 4.0 * model_.rotorThrustMinN();
  const double F_max = 4.0 * model_.rotorThrustMaxN();
  if (F < F_min || F > F_max) out.saturated = true;
  F = std::clamp(F, F_min, F_max);

  // eq. 11: attitude PD on Euler angles (yaw error wrapped to (-pi, pi]).
  const Vec3 el = eulerFromQuaternion(x.q_wb);
  Vec3 el_err = out.euler_des_rad - el;
  el_err.z() = wrapAngle(el_err.z());
  const Vec3 omega_des(0.0, 0.0, ref.yaw_rate_radps);
  const Vec3 alpha = k.kv_att_per_s.cwiseProduct(omega_des - x.omega_b_radps) + k.kp_att_per_s2.cwiseProduct(el_err);
  Vec3 M = model_.inertia_kgm2.cwiseProduct(alpha);
  if (!options_.paper_exact) M += x.omega_b_radps.cross(model_.inertia_kgm2.cwiseProduct(x.omega_b_radps));

  out.wrench_cmd.thrust_N = F;
  out.wrench_cmd.moment_b_Nm = M;
  bool rotor_sat = false;
  out.rotor_thrusts_N = mixRotorThrusts(model_, out.wrench_cmd, &rotor_sat);
  out.saturated = out.saturated || rotor_sat;
  out.wrench_applied = wrenchFromRotorThrusts(model_, out.rotor_thrusts_N);
  return out;
}

// ---- disturbance observer -------------------------------------------------------------------

DisturbanceObserver::DisturbanceObserver(const QuadrotorParams& model, double bandwidth_radps,
                                         double max_disturbance_mps2)
    : model_(model), w_(bandwidth_radps), max_d_(max_disturbance_mps2) {
  if (!(w_ > 0.0) || !std::isfinite(w_))
    throw InvalidArgument("DisturbanceObserver: bandwidth_radps must be positive, got " + std::to_string(w_));
  if (!(max_d_ >= 0.0) || !std::isfinite(max_d_))
    throw InvalidArgument("DisturbanceObserver: max_disturbance_mps2 must be >= 0, got " + std::to_string(max_d_));
}

void DisturbanceObserver::update(const QuadState& previous, const Wrench& applied, const QuadState& measured,
                                 double dt_s) {
  if (!started_) {
    v_hat_ = measured.v_w_mps;
    started_ = true;
    return;
  }
  const double m = model_.mass_kg;
  const Vec3 z_b = previous.q_wb.normalized() * Vec3::UnitZ();
  const Vec3 a_model = (applied.thrust_N / m) * z_b - model_.gravity_mps2 * Vec3::UnitZ() -
                       model_.linear_drag_Ns_per_m.cwiseProduct(previous.v_w_mps) / m;
  const Vec3 e = measured.v_w_mps - v_hat_;
  v_hat_ += dt_s * (a_model + d_hat_ + 2.0 * w_ * e);
  Vec3 d = d_hat_ + dt_s * w_ * w_ * e;
  limited_ = d.norm() > max_d_;
  if (limited_) d *= max_d_ / d.norm();
  d_hat_ = d;
}

ControlLoop::ControlLoop(const QuadrotorParams& model, const ControllerOptions& options, double dt_s)
    : controller_(model, options), dt_s_(dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw InvalidArgument("ControlLoop: dt_s must be positive, got " + std::to_string(dt_s));
  if (!options.paper_exact && options.observer_bandwidth_radps > 0.0)
    observer_.emplace(controller_.model(), options.observer_bandwidth_radps, options.max_disturbance_mps2);
}

ControlOutput ControlLoop::tick(const QuadState& measured, const FlatState& ref) {
  if (observer_) observer_->update(previous_.value_or(measured), applied_, measured, dt_s_);
  const ControlOutput u = controller_.compute(measured, ref, disturbanceEstimate());
  previous_ = measured;
  applied_ = u.wrench_applied;
  return u;
}

}  // namespace torrt
