#pragma once
// Keep-out and keep-in zones as obstacles of the collision checker (CheckerOptions::zones).
//
// A zone is a vertical prism: a simple polygon (local frame x, y) times a height band [min_z,
// max_z] (either end may be infinite). An exclusion zone is an obstacle: the forbidden set is the
// prism. An inclusion zone is a keep-in: the forbidden set is everything outside it. With several
// inclusion zones the allowed space is their union.
//
// zoneClearance(zones, p) is a certified lower bound on the distance from p to the forbidden set
// F = (union of exclusion prisms) united with (the complement of the union of inclusion prisms):
//   * to an exclusion prism P x [a, b]: hypot(d2(p.xy, P), max(0, a - p.z, p.z - b)), exact (the
//     distance to a product of sets in orthogonal subspaces), 0 inside;
//   * to the outside of one inclusion prism: min(d2(p.xy, boundary of P), p.z - a, b - p.z)
//     for p inside it, else 0, exact; the outside of the union of inclusion prisms lies in the
//     outside of each, so the largest of these is a lower bound on its distance;
// and the answer is the smallest of the exclusion terms and that largest inclusion term. The
// checker takes min(map clearance, zoneClearance), so the guarantee of collision_checker.hpp
// holds for the map and the zones together.
#include "torrt/core/types.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace torrt {

struct PrismZone {
  bool inclusion = false;               ///< false: keep out of the prism; true: stay inside
  std::vector<Eigen::Vector2d> ring_m;  ///< local frame x, y; not closed (first != last), >= 3 vertices
  double min_z_m = 0.0;                 ///< local frame height; may be -inf
  double max_z_m = 0.0;                 ///< local frame height; may be +inf
  std::string name;                     ///< a label for messages
  /// Throws InvalidArgument naming the zone: fewer than 3 vertices, a non-finite vertex, a NaN
  /// bound or min_z_m > max_z_m.
  void validate(std::size_t index) const;
};

/// Which term of zoneClearance is smallest, for messages.
struct ZoneProximity {
  double clearance_m = 0.0;  ///< zoneClearance
  long zone = -1;            ///< index of the zone that sets it (-1: no zones)
  bool inside = false;       ///< p is inside that exclusion zone, or outside every inclusion zone
};

/// The certified lower bound on the distance from p to the zones' forbidden set (above);
/// +infinity when there are no zones.
double zoneClearance(const std::vector<PrismZone>& zones, const Vec3& p);
/// The same, with the zone that sets it.
ZoneProximity zoneProximity(const std::vector<PrismZone>& zones, const Vec3& p);
/// True if (x, y) lies inside the polygon (even-odd rule; the boundary counts as inside).
bool insidePolygon(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& q);

}  // namespace torrt
