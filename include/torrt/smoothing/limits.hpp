#pragma once
// Kinematic limits of the vehicle: on the norms of v and a, and optionally on the vertical parts.
#include "torrt/core/types.hpp"

#include <optional>
#include <string>

namespace torrt {

/// The speed and acceleration allowed along one direction of motion.
struct DirectionalLimits {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};

struct KinematicLimits {
  double max_speed_mps = 5.0;                     ///< limit on |v|
  double max_accel_mps2 = 3.0;                    ///< limit on |a|
  std::optional<double> max_vertical_speed_mps;   ///< limit on |v_z|; unset: only the norm limit applies
  std::optional<double> max_vertical_accel_mps2;  ///< limit on |a_z|; unset: only the norm limit applies

  bool hasVerticalLimits() const { return max_vertical_speed_mps || max_vertical_accel_mps2; }
  /// The limits on straight motion along `direction` (any non-zero length): the norm limits,
  /// lowered to vertical limit / |u_z| where that is smaller (u = direction / |direction|).
  DirectionalLimits along(const Vec3& direction) const;
  /// Throws InvalidArgument naming `prefix` + the bad field and its value.
  void validate(const std::string& prefix = "") const;
};

}  // namespace torrt
