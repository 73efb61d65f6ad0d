#pragma once
// Cascaded position / attitude controller of the paper (section 6, eqs. 8-11), plus the parts a
// real vehicle needs and the slides leave out: tilt and thrust saturation, motor mixing with
// per-rotor saturation, yaw wrap-around, drag and gyroscopic feed-forward.
//
//   eq. 8   a     = a_des + K_v (v_des - v) + K_p (p_des - p)
//   eq. 9   phi   = (a_x sin psi_des - a_y cos psi_des) / g
//           theta = (a_x cos psi_des + a_y sin psi_des) / g,   psi = psi_des
//   eq. 10  F     = m (g + a_z)
//   eq. 11  M     = I (K_vm (omega_des - omega) + K_pm (el_des - el))
//
// With `paper_exact = true` exactly these are used (only the saturations remain). The default
// adds: drag feed-forward in eq. 8, the exact (large-angle) inversion of the thrust vector in place
// of the small-angle eq. 9, thrust tilt compensation in eq. 10 (F = m |a + g e_z|), and the
// gyroscopic term omega x I omega in eq. 11, and a disturbance observer whose estimate of the
// unmodelled acceleration (wind drag, mass error) is subtracted in eq. 8: the integral action the
// PD law lacks. See docs/flight.md.
#include "torrt/dynamics/quadrotor.hpp"

#include <optional>

namespace torrt {

struct ControllerGains {
  Vec3 kp_pos_per_s2{8.0, 8.0, 10.0};      ///< K_p of eq. 8 (per world axis)
  Vec3 kv_pos_per_s{5.0, 5.0, 6.0};        ///< K_v of eq. 8
  Vec3 kp_att_per_s2{300.0, 300.0, 60.0};  ///< K_pm of eq. 11 (roll, pitch, yaw)
  Vec3 kv_att_per_s{34.0, 34.0, 14.0};     ///< K_vm of eq. 11 (body p, q, r)
};

struct ControllerOptions {
  ControllerGains gains;
  bool paper_exact = false;             ///< true: eqs. 8-11 verbatim (small-angle eq. 9, F = m (g + a_z))
  double max_tilt_rad = 0.7;            ///< desired roll/pitch are scaled down to this tilt (~40 deg)
  double max_acceleration_mps2 = 15.0;  ///< |a| of eq. 8 is clipped to this
  /// Disturbance observer (ignored with paper_exact): a second-order velocity observer with both
  /// poles at -observer_bandwidth_radps estimates the acceleration the model does not explain.
  /// 0 turns it off (the PD law alone).
  double observer_bandwidth_radps = 12.0;
  /// Anti-windup: |estimate| is held at this bound [m/s^2] (a 1 kg vehicle in 15 m/s of wind
  /// needs ~1.5 m/s^2 with the default drag).
  double max_disturbance_mps2 = 5.0;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

struct ControlOutput {
  Vec3 a_cmd_w_mps2{Vec3::Zero()};     ///< eq. 8 (after clipping)
  Vec3 euler_des_rad{Vec3::Zero()};    ///< eq. 9 (after tilt saturation)
  Wrench wrench_cmd;                   ///< eqs. 10-11 (after thrust saturation)
  Vec4 rotor_thrusts_N{Vec4::Zero()};  ///< mixed and saturated per-rotor commands
  Wrench wrench_applied;               ///< the wrench the saturated rotor thrusts produce
  bool saturated = false;              ///< any saturation (tilt, thrust, rotor) was active
};

/// Rotor thrusts for a wrench, each clipped to [rotorThrustMinN, rotorThrustMaxN]. When the
/// rotors saturate, yaw authority is given up first (roll/pitch and thrust keep priority).
Vec4 mixRotorThrusts(const QuadrotorParams& params, const Wrench& wrench, bool* saturated = nullptr);

class Controller {
 public:
  /// `model` is what the controller believes about the vehicle (it may differ from the plant).
  Controller(const QuadrotorParams& model, const ControllerOptions& options);

  /// One control step: the state the controller sees, the desired state of eq. 5, and an estimate
  /// of the unmodelled acceleration to cancel (world frame; ignored with paper_exact).
  ControlOutput compute(const QuadState& x, const FlatState& ref, const Vec3& disturbance_w_mps2 = Vec3::Zero()) const;

  const QuadrotorParams& model() const { return model_; }
  const ControllerOptions& options() const { return options_; }

 private:
  QuadrotorParams model_;
  ControllerOptions options_;
  Mat4 allocation_inverse_;
};

/// Estimates the acceleration the controller's model does not explain (wind drag, a mass or
/// thrust error) from the measured velocity and the wrench the rotors produced:
///   v_hat' = a_model + d_hat + 2 w (v - v_hat),   d_hat' = w^2 (v - v_hat),
/// a_model = F R e_z / m - g e_z - D v / m (still-air drag). Both error poles sit at -w. Because
/// a_model uses the thrust actually produced (after rotor saturation), a saturated tick does not
/// wind the estimate up; |d_hat| is also held at max_disturbance_mps2. Euler-discretised at the
/// controller's period.
class DisturbanceObserver {
 public:
  DisturbanceObserver(const QuadrotorParams& model, double bandwidth_radps, double max_disturbance_mps2);
  /// Advances over dt_s: `previous` is the state measured at the last tick and `applied` the wrench
  /// held since then; `measured` is the state now. The first call only initialises.
  void update(const QuadState& previous, const Wrench& applied, const QuadState& measured, double dt_s);
  const Vec3& estimate() const { return d_hat_; }
  bool limited() const { return limited_; }  ///< the bound held the last update

 private:
  QuadrotorParams model_;
  double w_, max_d_;
  bool started_ = false, limited_ = false;
  Vec3 v_hat_{Vec3::Zero()}, d_hat_{Vec3::Zero()};
};

/// The controller with its memory: what a flight runs at each tick. Without an observer (paper
/// mode, or bandwidth 0) it is exactly Controller::compute.
class ControlLoop {
 public:
  ControlLoop(const QuadrotorParams& model, const ControllerOptions& options, double dt_s);
  /// One tick on the state the sensors report.
  ControlOutput tick(const QuadState& measured, const FlatState& ref);
  const Controller& controller() const { return controller_; }
  /// The current disturbance estimate [m/s^2, world] (zero without an observer).
  Vec3 disturbanceEstimate() const { return observer_ ? observer_->estimate() : Vec3::Zero(); }

 private:
  Controller controller_;
  double dt_s_;
  std::optional<DisturbanceObserver> observer_;
  std::optional<QuadState> previous_;
  Wrench applied_;
};

}  // namespace torrt
