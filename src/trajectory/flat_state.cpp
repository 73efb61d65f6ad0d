#include "torrt/trajectory/flat_state.hpp"

#include <cmath>

namespace torrt {

bool FlatState::allFinite() const {
  return std::isfinite(t_s) && p_w_m.allFinite() && v_w_mps.allFinite() && a_w_mps2.allFinite() &&
         std::isfinite(yaw_rad) && std::isfinite(yaw_rate_radps);
}

double wrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace torrt
