#pragma once
// The desired (flat) state of paper eq. 5, Tra_state = [p, v, a, psi, psi_dot], stamped with its
// time. The smoother samples it from a Trajectory, trajectory.csv stores it row by row, the
// simulator asks its reference for it and the controller tracks it.
#include "torrt/core/types.hpp"

namespace torrt {

/// One desired state at time t_s (paper eq. 5). World frame ENU, SI units.
struct FlatState {
  double t_s = 0.0;
  Vec3 p_w_m{Vec3::Zero()};     ///< position [m]
  Vec3 v_w_mps{Vec3::Zero()};   ///< velocity [m/s]
  Vec3 a_w_mps2{Vec3::Zero()};  ///< acceleration [m/s^2]
  double yaw_rad = 0.0;         ///< heading psi, in (-pi, pi] when produced by torrt
  double yaw_rate_radps = 0.0;  ///< psi_dot

  bool allFinite() const;
};

/// Wraps an angle to (-pi, pi] (exact: IEEE remainder, no rounding of angle + pi).
double wrapAngle(double angle_rad);

}  // namespace torrt
