#include "torrt/smoothing/limits.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace torrt {

DirectionalLimits KinematicLimits::along(const Vec3& direction) const {
  const double uz = std::abs(direction.z()) / direction.norm();
  DirectionalLimits l{max_speed_mps, max_accel_mps2};
  if (max_vertical_speed_mps && uz > 0.0) l.speed_mps = std::min(l.speed_mps, *max_vertical_speed_mps / uz);
  if (max_vertical_accel_mps2 && uz > 0.0) l.accel_mps2 = std::min(l.accel_mps2, *max_vertical_accel_mps2 / uz);
  return l;
}

void KinematicLimits::validate(const std::string& prefix) const {
  auto requirePositive = [&](double v, const char* field) {
    if (std::isfinite(v) && v > 0.0) return;
    std::ostringstream os;
    os.precision(10);
    os << prefix << field << ": must be > 0 and finite, got " << v;
    throw InvalidArgument(os.str());
  };
  requirePositive(max_speed_mps, "max_speed_mps");
  requirePositive(max_accel_mps2, "max_accel_mps2");
  if (max_vertical_speed_mps) requirePositive(*max_vertical_speed_mps, "max_vertical_speed_mps");
  if (max_vertical_accel_mps2) requirePositive(*max_vertical_accel_mps2, "max_vertical_accel_mps2");
}

}  // namespace torrt
