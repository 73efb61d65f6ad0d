#include "torrt/dynamics/quadrotor.hpp"

#include "torrt/core/error.hpp"

#include <Eigen/Geometry>  // cross()

#include <cmath>
#include <string>

namespace torrt {

namespace {

void requirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InvalidArgument(std::string("QuadrotorParams: ") + field + " must be positive and finite, got " +
                          std::to_string(value));
}

}  // namespace

void QuadrotorParams::validate() const {
  requirePositive(mass_kg, "mass_kg");
  requirePositive(inertia_kgm2.x(), "inertia_kgm2.x");
  requirePositive(inertia_kgm2.y(), "inertia_kgm2.y");
  requirePositive(inertia_kgm2.z(), "inertia_kgm2.z");
  requirePositive(arm_length_m, "arm_length_m");
  requirePositive(thrust_coeff_N_per_radps2, "thrust_coeff_N_per_radps2");
  requirePositive(drag_coeff_Nm_per_radps2, "drag_coeff_Nm_per_radps2");
  requirePositive(rotor_speed_max_radps, "rotor_speed_max_radps");
  requirePositive(gravity_mps2, "gravity_mps2");
  if (!(rotor_speed_min_radps >= 0.0) || !(rotor_speed_min_radps < rotor_speed_max_radps))
    throw InvalidArgument("QuadrotorParams: rotor_speed_min_radps must be in [0, rotor_speed_max_radps), got " +
                          std::to_string(rotor_speed_min_radps));
  for (int i = 0; i < 3; ++i)
    if (!(linear_drag_Ns_per_m[i] >= 0.0) || !std::isfinite(linear_drag_Ns_per_m[i]))
      throw InvalidArgument("QuadrotorParams: linear_drag_Ns_per_m must be >= 0 and finite, got " +
                            std::to_string(linear_drag_Ns_per_m[i]));
  if (!(motor_time_constant_s >= 0.0) || !std::isfinite(motor_time_constant_s))
    throw InvalidArgument("QuadrotorParams: motor_time_constant_s must be >= 0, got " +
                          std::to_string(motor_time_constant_s));
  if (4.0 * rotorThrustMaxN() <= hoverThrustN())
    throw InvalidArgument("QuadrotorParams: rotors cannot lift the vehicle (4 * max rotor thrust " +
                          std::to_string(4.0 * rotorThrustMaxN()) + " N <= weight " + std::to_string(hoverThrustN()) +
                          " N)");
}

Mat4 QuadrotorParams::allocationMatrix() const {
  const double a = arm_length_m / std::sqrt(2.0);
  const double k = yawTorquePerThrustM();
  // Rotor positions (x, y) in FLU and spin sign s (+1: clockwise from above -> +z reaction).
  const double xs[4] = {a, -a, -a, a};
  const double ys[4] = {a, a, -a, -a};
  const double spin[4] = {1.0, -1.0, 1.0, -1.0};
  Mat4 A;
  for (int i = 0; i < 4; ++i) {
    A(0, i) = 1.0;
    A(1, i) = ys[i];   // Mx = sum y_i f_i   (r x f with f along +z: (y f, -x f, 0))
    A(2, i) = -xs[i];  // My = -sum x_i f_i
    A(3, i) = spin[i] * k;
  }
  return A;
}

// ---- state vector ----------------------------------------------------------------------------

QuadState::Vector QuadState::toVector() const {
  Vector x;
  x.segment<3>(0) = p_w_m;
  x.segment<3>(3) = v_w_mps;
  x(6) = q_wb.w();
  x(7) = q_wb.x();
  x(8) = q_wb.y();
  x(9) = q_wb.z();
  x.segment<3>(10) = omega_b_radps;
  return x;
}

QuadState QuadState::fromVector(const Vector& x) {
  QuadState s;
  s.p_w_m = x.segment<3>(0);
  s.v_w_mps = x.segment<3>(3);
  s.q_wb = Eigen::Quaterniond(x(6), x(7), x(8), x(9));
  s.omega_b_radps = x.segment<3>(10);
  return s;
}

bool QuadState::allFinite() const { return toVector().allFinite(); }

// ---- conversions -----------------------------------------------------------------------------

Vec3 eulerFromQuaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double s = std::max(-1.0, std::min(1.0, 2.0 * (w * y - z * x)));
  const double pitch = std::asin(s);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return Vec3(roll, pitch, yaw);
}

Eigen::Quaterniond quaternionFromEuler(const Vec3& e) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(e.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(e.y(), Vec3::UnitY()) *
                            Eigen::AngleAxisd(e.x(), Vec3::UnitX()))
      .normalized();
}

double tiltAngle(const Eigen::Quaterniond& q_wb) {
  const Vec3 z_b = q_wb.normalized() * Vec3::UnitZ();
  return std::acos(std::max(-1.0, std::min(1.0, z_b.z())));
}

QState toQState(const QuadState& x) {
  QState q;
  q.p_w_m = x.p_w_m;
  q.v_w_mps = x.v_w_mps;
  q.euler_rad = eulerFromQuaternion(x.q_wb);
  q.omega_b_radps = x.omega_b_radps;
  return q;
}

QuadState toQuadState(const QState& q) {
  QuadState x;
  x.p_w_m = q.p_w_m;
  x.v_w_mps = q.v_w_mps;
  x.q_wb = quaternionFromEuler(q.euler_rad);
  x.omega_b_radps = q.omega_b_radps;
  return x;
}

QState qStateFromFlatState(const FlatState& t, double gravity_mps2) {
  QState q;
  q.p_w_m = t.p_w_m;
  q.v_w_mps = t.v_w_mps;
  // Flatness: the thrust axis is along a + g e_z (Mellinger & Kumar 2011). The body x axis is
  // chosen orthogonal to y_c = Rz(psi) e_y, so that the Z-Y-X Euler yaw is exactly psi (the yaw
  // of eq. 9). Falls back to level if the thrust vanishes.
  Vec3 z_b = t.a_w_mps2 + gravity_mps2 * Vec3::UnitZ();
  if (z_b.norm() < 1e-9) z_b = Vec3::UnitZ();
  z_b.normalize();
  const Vec3 y_c(-std::sin(t.yaw_rad), std::cos(t.yaw_rad), 0.0);
  Vec3 x_b = y_c.cross(z_b);
  if (x_b.norm() < 1e-9) x_b = Vec3(std::cos(t.yaw_rad), std::sin(t.yaw_rad), 0.0);
  x_b.normalize();
  const Vec3 y_b = z_b.cross(x_b);
  Mat3 R;
  R.col(0) = x_b;
  R.col(1) = y_b;
  R.col(2) = z_b;
  q.euler_rad = eulerFromQuaternion(Eigen::Quaterniond(R));
  // Constant yaw rate about the world z axis, expressed in the body frame.
  q.omega_b_radps = R.transpose() * Vec3(0.0, 0.0, t.yaw_rate_radps);
  return q;
}

FlatState flatStateFromQuadState(const QuadState& x, const Vec3& a_w_mps2) {
  FlatState t;
  t.p_w_m = x.p_w_m;
  t.v_w_mps = x.v_w_mps;
  t.a_w_mps2 = a_w_mps2;
  t.yaw_rad = eulerFromQuaternion(x.q_wb).z();
  // Yaw rate of Z-Y-X Euler angles: psi' = (q sin(phi) + r cos(phi)) / cos(theta).
  const Vec3 e = eulerFromQuaternion(x.q_wb);
  const double c_theta = std::cos(e.y());
  t.yaw_rate_radps = std::abs(c_theta) > 1e-9
                         ? (x.omega_b_radps.y() * std::sin(e.x()) + x.omega_b_radps.z() * std::cos(e.x())) / c_theta
                         : 0.0;
  return t;
}

// ---- equations of motion ---------------------------------------------------------------------

QuadState::Vector quadrotorDerivative(const QuadrotorParams& params, const QuadState::Vector& x, const Wrench& wrench,
                                      const Vec3& wind_w_mps) {
  QuadState::Vector dx;
  const Vec3 v = x.segment<3>(3);
  const double qw = x(6), qx = x(7), qy = x(8), qz = x(9);
  const Vec3 w = x.segment<3>(10);

  // Thrust direction R e_z from the (possibly slightly unnormalised) quaternion, normalised so
  // that a drifting norm does not scale the force.
  const double n2 = qw * qw + qx * qx + qy * qy + qz * qz;
  const Vec3 z_b(2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx), qw * qw - qx * qx - qy * qy + qz * qz);
  const double inv_m = 1.0 / params.mass_kg;

  dx.segment<3>(0) = v;
  dx.segment<3>(3) = (wrench.thrust_N * inv_m / n2) * z_b - params.gravity_mps2 * Vec3::UnitZ() -
                     inv_m * params.linear_drag_Ns_per_m.cwiseProduct(v - wind_w_mps);
  // q' = 1/2 q (x) [0, w]
  dx(6) = 0.5 * (-qx * w.x() - qy * w.y() - qz * w.z());
  dx(7) = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
  dx(8) = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
  dx(9) = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());
  const Vec3& J = params.inertia_kgm2;
  const Vec3 Jw = J.cwiseProduct(w);
  dx.segment<3>(10) = (wrench.moment_b_Nm - w.cross(Jw)).cwiseQuotient(J);
  return dx;
}

Wrench wrenchFromRotorThrusts(const QuadrotorParams& params, const Vec4& f) {
  const Vec4 u = params.allocationMatrix() * f;
  Wrench w;
  w.thrust_N = u(0);
  w.moment_b_Nm = u.tail<3>();
  return w;
}

}  // namespace torrt
