#pragma once
// Geofences from GeoJSON (RFC 7946: WGS84, longitude first). Accepted: a FeatureCollection, a
// single Feature or a bare Polygon/MultiPolygon geometry. Each Polygon (and each polygon of a
// MultiPolygon) becomes one zone; its exterior ring must be closed and holes are rejected.
// Feature properties (all optional):
//   "type"       "exclusion" (default) or "inclusion"
//   "min_alt_m"  lowest map height of the zone  [m, the map's heights; default: unbounded]
//   "max_alt_m"  highest map height of the zone [m; default: unbounded]
//   "name"       a label
// Every error is one IoError line naming the file, the feature index and the field.
#include "torrt/geo/crs.hpp"
#include "torrt/geo/mission.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace torrt {

/// Parses GeoJSON text; file_name is only used in error messages. Throws IoError.
std::vector<GeoZone> readGeofenceGeoJson(const std::string& text, const std::string& file_name);

/// A zone in map metres, for the collision checker.
struct MapZone {
  ZoneKind kind = ZoneKind::Exclusion;
  std::vector<Eigen::Vector2d> ring_m;  ///< easting, northing in map metres; not closed
  double min_alt_m = 0.0;               ///< map height (may be -inf)
  double max_alt_m = 0.0;               ///< map height (may be +inf)
  std::string name;
};

/// The zones in map metres (GeoTransform::fromLonLat of each vertex).
std::vector<MapZone> zonesToMap(const std::vector<GeoZone>& zones, const GeoTransform& transform);

}  // namespace torrt
