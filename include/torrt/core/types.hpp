#pragma once
// Basic geometric types. SI units, ENU world frame.
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace torrt {

inline constexpr double kPi = 3.14159265358979323846;  ///< the one pi of the library

using Vec3 = Eigen::Vector3d;    ///< a position or direction in the world frame [m]
using Vec3f = Eigen::Vector3f;   ///< storage type of map points (float, like PCL)
using Path = std::vector<Vec3>;  ///< a polyline of waypoints, start first

/// Axis-aligned box [min, max]; an empty box has min > max.
struct Aabb {
  Vec3 min_m{Vec3::Constant(std::numeric_limits<double>::infinity())};
  Vec3 max_m{Vec3::Constant(-std::numeric_limits<double>::infinity())};

  Aabb() = default;
  Aabb(const Vec3& lo, const Vec3& hi) : min_m(lo), max_m(hi) {}

  bool empty() const { return (min_m.array() > max_m.array()).any(); }
  bool contains(const Vec3& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  void extend(const Vec3& p) {
    min_m = min_m.cwiseMin(p);
    max_m = max_m.cwiseMax(p);
  }
  /// Grows to hold box b too (nothing for an empty b).
  void extend(const Aabb& b) {
    if (!b.empty()) extend(b.min_m), extend(b.max_m);
  }
  Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max_m - min_m); }
  Vec3 center() const { return 0.5 * (min_m + max_m); }
};

/// Length of a polyline [m].
double pathLength(const Path& path);

/// "x,y,z" for messages: each to the millimetre, trailing zeros dropped (447419.3, not 447419).
std::string formatVec(const Vec3& v);

}  // namespace torrt
