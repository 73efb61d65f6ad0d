// Prism zones: exact distances to a polygon times a height band (see collision/zones.hpp).
#include "torrt/collision/zones.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace torrt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from q to the polygon's boundary (the closed ring's edges).
double boundaryDistance(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& q) {
  double best2 = kInf;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best2 = std::min(best2, (a + t * ab - q).squaredNorm());
  }
  return std::sqrt(best2);
}

// Distance from p to the prism (0 inside).
double toPrism(const PrismZone& z, const Vec3& p) {
  const Eigen::Vector2d q(p.x(), p.y());
  const double dh = insidePolygon(z.ring_m, q) ? 0.0 : boundaryDistance(z.ring_m, q);
  const double dv = std::max({0.0, z.min_z_m - p.z(), p.z() - z.max_z_m});
  return std::hypot(dh, dv);
}

// Distance from p to the outside of the prism (0 outside).
double toOutside(const PrismZone& z, const Vec3& p) {
  const Eigen::Vector2d q(p.x(), p.y());
  if (!insidePolygon(z.ring_m, q) || p.z() < z.min_z_m || p.z() > z.max_z_m) return 0.0;
  return std::min({boundaryDistance(z.ring_m, q), p.z() - z.min_z_m, z.max_z_m - p.z()});
}

}  // namespace

void PrismZone::validate(std::size_t index) const {
  const std::string which = "zones[" + std::to_string(index) + "]" + (name.empty() ? "" : " '" + name + "'");
  if (ring_m.size() < 3)
    throw InvalidArgument(which + ": ring_m has " + std::to_string(ring_m.size()) + " vertices (needs 3)");
  for (const auto& v : ring_m)
    if (!v.allFinite()) throw InvalidArgument(which + ": ring_m has a non-finite vertex");
  if (std::isnan(min_z_m) || std::isnan(max_z_m) || min_z_m > max_z_m)
    throw InvalidArgument(which + ": min_z_m " + std::to_string(min_z_m) + " is not <= max_z_m " +
                          std::to_string(max_z_m));
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& q) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  // The boundary counts as inside (a point on an edge is at distance 0 either way).
  return in || boundaryDistance(ring, q) == 0.0;
}

ZoneProximity zoneProximity(const std::vector<PrismZone>& zones, const Vec3& p) {
  ZoneProximity r;
  r.clearance_m = kInf;
  double keep_in = -1.0;
  long keep_in_zone = -1;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const PrismZone& z = zones[i];
    if (z.inclusion) {
      const double d = toOutside(z, p);
      if (d > keep_in) {
        keep_in = d;
        keep_in_zone = static_cast<long>(i);
      }
    } else {
      const double d = toPrism(z, p);
      if (d < r.clearance_m) {
        r.clearance_m = d;
        r.zone = static_cast<long>(i);
        r.inside = d == 0.0;
      }
    }
  }
  if (keep_in_zone >= 0 && keep_in < r.clearance_m) {
    r.clearance_m = keep_in;
    r.zone = keep_in_zone;
    r.inside = keep_in == 0.0;  // outside every inclusion zone
  }
  return r;
}

double zoneClearance(const std::vector<PrismZone>& zones, const Vec3& p) {
  return zones.empty() ? kInf : zoneProximity(zones, p).clearance_m;
}

}  // namespace torrt
