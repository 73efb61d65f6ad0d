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
// gyroscopic term omega x I omega in eq. 11. See docs/flight.md.
#include "torrt/dynamics/quadrotor.hpp"

namespace torrt {

struct ControllerGains {
  Vec3 kp_pos_per_s2{8.0, 8.0, 10.0};    ///< K_p of eq. 8 (per world axis)
  Vec3 kv_pos_per_s{5.0, 5.0, 6.0};      ///< K_v of eq. 8
  Vec3 kp_att_per_s2{300.0, 300.0, 60.0};  ///< K_pm of eq. 11 (roll, pitch, yaw)
  Vec3 kv_att_per_s{34.0, 34.0, 14.0};     ///< K_vm of eq. 11 (body p, q, r)
};

struct ControllerOptions {
  ControllerGains gains;
  bool paper_exact = false;           ///< true: eqs. 8-11 verbatim (small-angle eq. 9, F = m (g + a_z))
  double max_tilt_rad = 0.7;          ///< desired roll/pitch are scaled down to this tilt (~40 deg)
  double max_acceleration_mps2 = 15.0;  ///< |a| of eq. 8 is clipped to this
  void validate() const;              ///< throws InvalidArgument naming the bad field
};

struct ControlOutput {
  Vec3 a_cmd_w_mps2{Vec3::Zero()};   ///< eq. 8 (after clipping)
  Vec3 euler_des_rad{Vec3::Zero()};  ///< eq. 9 (after tilt saturation)
  Wrench wrench_cmd;                 ///< eqs. 10-11 (after thrust saturation)
  Vec4 rotor_thrusts_N{Vec4::Zero()};  ///< mixed and saturated per-rotor commands
  Wrench wrench_applied;             ///< the wrench the saturated rotor thrusts produce
  bool saturated = false;            ///< any saturation (tilt, thrust, rotor) was active
};

/// Rotor thrusts for a wrench, each clipped to [rotorThrustMinN, rotorThrustMaxN]. When the
/// rotors saturate, yaw authority is given up first (roll/pitch and thrust keep priority).
Vec4 mixRotorThrusts(const QuadrotorParams& params, const Wrench& wrench, bool* saturated = nullptr);

class Controller {
 public:
  /// `model` is what the controller believes about the vehicle (it may differ from the plant).
  Controller(const QuadrotorParams& model, const ControllerOptions& options);

  /// One control step: the state the controller sees, the desired state of eq. 5.
  ControlOutput compute(const QuadState& x, const FlatState& ref) const;

  const QuadrotorParams& model() const { return model_; }
  const ControllerOptions& options() const { return options_; }

 private:
  QuadrotorParams model_;
  ControllerOptions options_;
  Mat4 allocation_inverse_;
};

}  // namespace torrt
