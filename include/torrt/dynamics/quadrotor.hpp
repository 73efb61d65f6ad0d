#pragma once
// Rigid-body quadrotor model (paper section 6, eqs. 5-7; the eq. 5 state is trajectory/FlatState) and its equations of
// motion.
//
// Frames: world ENU (z up, gravity along -z), body FLU (x forward, y left, z up; the rotors
// push along +z_b). Euler angles are Z-Y-X (yaw psi, pitch theta, roll phi):
// R_wb = Rz(psi) Ry(theta) Rx(phi), so a positive pitch tilts the thrust towards +x_w and a
// positive roll towards -y_w, matching the signs of eq. 9.
//
// Rotor layout ("X" configuration, seen from above, FLU):
//   rotor 0 front-left  (+a, +a), spins clockwise         a = arm_length / sqrt(2)
//   rotor 1 rear-left   (-a, +a), spins counter-clockwise
//   rotor 2 rear-right  (-a, -a), spins clockwise
//   rotor 3 front-right (+a, -a), spins counter-clockwise
// A rotor spinning clockwise (seen from above) pushes a counter-clockwise (+z_b) reaction torque
// of (drag_coeff / thrust_coeff) * f_i onto the body.
#include "torrt/core/types.hpp"
#include "torrt/trajectory/flat_state.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace torrt {

using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

/// Physical parameters. The defaults describe a ~1 kg, 450 mm-class quadrotor (F450 frame,
/// 10" propellers, 4S battery): hover thrust 2.45 N per rotor, thrust-to-weight ratio ~2.
struct QuadrotorParams {
  double mass_kg = 1.0;
  Vec3 inertia_kgm2{0.0082, 0.0082, 0.0149};  ///< principal moments (diagonal inertia, body frame)
  double arm_length_m = 0.225;                ///< rotor hub to centre of mass
  double thrust_coeff_N_per_radps2 = 1.0e-5;  ///< f_i = k_f w_i^2
  double drag_coeff_Nm_per_radps2 = 1.6e-7;   ///< rotor reaction torque tau_i = k_m w_i^2
  double rotor_speed_min_radps = 100.0;       ///< idle speed (rotors never stop in flight)
  double rotor_speed_max_radps = 700.0;       ///< 4.9 N per rotor at full speed
  double gravity_mps2 = 9.81;
  /// Linear aerodynamic drag on the velocity relative to the air, F = -D (v - wind), body-
  /// independent, per world axis [N s/m]. Set to zero for the drag-free model. Without drag the
  /// wind has no effect on the vehicle.
  Vec3 linear_drag_Ns_per_m{0.10, 0.10, 0.15};
  /// First-order motor dynamics: rotor thrust follows the command with this time constant.
  /// 0 = instantaneous (the default; the rotor thrusts are then not integrated).
  double motor_time_constant_s = 0.0;

  /// Throws InvalidArgument naming the bad field.
  void validate() const;

  double rotorThrustMinN() const { return thrust_coeff_N_per_radps2 * rotor_speed_min_radps * rotor_speed_min_radps; }
  double rotorThrustMaxN() const { return thrust_coeff_N_per_radps2 * rotor_speed_max_radps * rotor_speed_max_radps; }
  /// Yaw reaction torque per newton of thrust [m].
  double yawTorquePerThrustM() const { return drag_coeff_Nm_per_radps2 / thrust_coeff_N_per_radps2; }
  double hoverThrustN() const { return mass_kg * gravity_mps2; }
  Mat3 inertiaMatrix() const { return inertia_kgm2.asDiagonal(); }
  /// Allocation matrix: [F, Mx, My, Mz]^T = A * [f_0 .. f_3]^T.
  Mat4 allocationMatrix() const;
};

/// eq. 6: the vehicle state, 13 numbers [p, v, q_wxyz, omega].
struct QuadState {
  static constexpr int kSize = 13;
  using Vector = Eigen::Matrix<double, kSize, 1>;

  Vec3 p_w_m{Vec3::Zero()};
  Vec3 v_w_mps{Vec3::Zero()};
  Eigen::Quaterniond q_wb{Eigen::Quaterniond::Identity()};  ///< body-to-world rotation
  Vec3 omega_b_radps{Vec3::Zero()};                         ///< body rates p, q, r

  /// [p(3), v(3), qw, qx, qy, qz, omega(3)]
  Vector toVector() const;
  static QuadState fromVector(const Vector& x);
  bool allFinite() const;
};

/// eq. 7: the "middle" state [p, v, euler(roll, pitch, yaw), omega].
struct QState {
  Vec3 p_w_m{Vec3::Zero()};
  Vec3 v_w_mps{Vec3::Zero()};
  Vec3 euler_rad{Vec3::Zero()};  ///< roll phi, pitch theta, yaw psi (Z-Y-X)
  Vec3 omega_b_radps{Vec3::Zero()};
};

/// Collective thrust along +z_b and body moments: the controller's output (eqs. 10-11).
struct Wrench {
  double thrust_N = 0.0;
  Vec3 moment_b_Nm{Vec3::Zero()};
};

// ---- conversions (eqs. 5 <-> 6 <-> 7) ------------------------------------------------------

/// Z-Y-X Euler angles (roll, pitch, yaw) of a rotation; pitch in [-pi/2, pi/2], others in (-pi, pi].
Vec3 eulerFromQuaternion(const Eigen::Quaterniond& q_wb);
/// The rotation Rz(yaw) Ry(pitch) Rx(roll) as a unit quaternion.
Eigen::Quaterniond quaternionFromEuler(const Vec3& euler_rad);
/// eq. 6 -> eq. 7.
QState toQState(const QuadState& x);
/// eq. 7 -> eq. 6.
QuadState toQuadState(const QState& q);
/// eq. 5 -> eq. 7 by differential flatness: the attitude whose thrust axis is along a + g e_z
/// with the desired yaw, and the body rates of a constant-yaw-rate motion (jerk is not in eq. 5,
/// so roll and pitch rates are taken as zero).
QState qStateFromFlatState(const FlatState& t, double gravity_mps2);
/// eq. 6 -> eq. 5: position and velocity, acceleration from the given thrust (if known), yaw;
/// t_s is left 0 (the vehicle state carries no time).
FlatState flatStateFromQuadState(const QuadState& x, const Vec3& a_w_mps2 = Vec3::Zero());
/// Tilt of the body z axis from the world vertical [rad].
double tiltAngle(const Eigen::Quaterniond& q_wb);

// ---- equations of motion -------------------------------------------------------------------

/// Time derivative of the 13-state vector (a pure function):
///   p'     = v
///   v'     = -g e_z + (F / m) R e_z - (D / m)(v - wind)
///   q'     = 1/2 q (x) [0, omega]
///   omega' = I^-1 (M - omega x I omega)
/// The quaternion is not renormalised here; the integrator projects it back (see sim/).
QuadState::Vector quadrotorDerivative(const QuadrotorParams& params, const QuadState::Vector& x, const Wrench& wrench,
                                      const Vec3& wind_w_mps = Vec3::Zero());

/// Wrench produced by four rotor thrusts [N] (allocation matrix).
Wrench wrenchFromRotorThrusts(const QuadrotorParams& params, const Vec4& rotor_thrusts_N);

}  // namespace torrt
