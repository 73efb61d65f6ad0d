#pragma once
// Geo-referenced mission exports for ground stations (QGroundControl, Mission Planner; PX4 and
// ArduPilot) and GIS viewers. The module knows nothing of the planner: it takes plain data.
//
//   Mission (map metres) --georeference(transform)--> GeoMission (lon/lat, altitudes)
//   GeoMission --> qgcPlanJson / qgcWplText / pathGeoJson / pathKml   (file text; no file I/O)
//
// Altitudes. Every export writes altitudes relative to home (the ground below the start, whose map
// height is given) unless the mission asks for absolute altitudes and the CRS's heights convert
// (GeoTransform::hasAbsoluteAltitude); then the mission files use heights above mean sea level
// (EGM96: MAV_FRAME_GLOBAL, KML "absolute") and the GeoJSON heights above the WGS84 ellipsoid
// (RFC 7946). GeoMission::notes says which was done and what a format could not carry.
//
// Numbers are written deterministically: latitude and longitude with 9 decimals (0.1 mm),
// altitudes and distances with 3 (1 mm).
#include "torrt/core/types.hpp"
#include "torrt/geo/crs.hpp"

#include <limits>
#include <string>
#include <vector>

namespace torrt {

enum class MissionEnd { Land, ReturnToLaunch };
enum class ZoneKind { Exclusion, Inclusion };
/// MAV_AUTOPILOT values written as the plan's firmwareType.
enum class Autopilot { Generic = 0, ArduPilot = 3, Px4 = 12 };

/// A geofence zone: a simple polygon in WGS84 with an altitude band in map heights.
struct GeoZone {
  ZoneKind kind = ZoneKind::Exclusion;
  std::vector<LonLat> ring;  ///< vertices, not closed (first != last), any orientation
  double min_alt_m = -std::numeric_limits<double>::infinity();  ///< map height
  double max_alt_m = std::numeric_limits<double>::infinity();   ///< map height
  std::string name;
};

struct Mission {
  std::vector<Vec3> waypoints_m;  ///< map metres, start first (the certified path's vertices)
  double home_height_m = 0.0;     ///< map height of home, the take-off point
  /// Home's horizontal position (map metres); NaN: below waypoints_m.front().
  double home_x_m = std::numeric_limits<double>::quiet_NaN();
  double home_y_m = std::numeric_limits<double>::quiet_NaN();
  /// Map height of the scanned ground below each waypoint (path.kml's relativeToGround heights
  /// where no absolute altitude converts); empty: unknown.
  std::vector<double> ground_heights_m;
  double cruise_speed_mps = 5.0;
  double hover_speed_mps = 5.0;
  double acceptance_radius_m = 1.0;  ///< MAV_CMD_NAV_WAYPOINT param 2
  MissionEnd end = MissionEnd::Land;
  std::vector<GeoZone> zones;
  bool absolute_altitude = false;  ///< ask for MSL altitudes (used only where the datum converts)
  Autopilot autopilot = Autopilot::Px4;
  std::string name = "torrt mission";
  /// Throws InvalidArgument: fewer than 2 waypoints, non-finite coordinates, speeds or radius <= 0,
  /// a zone with fewer than 3 vertices or min_alt_m > max_alt_m.
  void validate() const;
};

enum class AltitudeFrame { RelativeToHome, Msl };

struct GeoWaypoint {
  LonLat ll;
  double alt_rel_home_m = 0.0;                                        ///< map height minus home_height_m
  double alt_msl_m = std::numeric_limits<double>::quiet_NaN();        ///< NaN unless absolute
  double alt_ellipsoid_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN unless absolute
  /// Height above the scanned ground below it (Mission::ground_heights_m); NaN if unknown.
  double alt_above_ground_m = std::numeric_limits<double>::quiet_NaN();
};

struct GeoMission {
  GeoWaypoint home;
  std::vector<GeoWaypoint> waypoints;                            ///< start first
  AltitudeFrame altitude_frame = AltitudeFrame::RelativeToHome;  ///< of the mission files
  bool has_ellipsoid_heights = false;  ///< GeoJSON positions carry a third (ellipsoid) element
  double home_height_m = 0.0;          ///< map height of home, to express zone bands
  double cruise_speed_mps = 5.0;
  double hover_speed_mps = 5.0;
  double acceptance_radius_m = 1.0;
  MissionEnd end = MissionEnd::Land;
  Autopilot autopilot = Autopilot::Px4;
  std::string name;
  std::vector<GeoZone> zones;
  GeoTransformReport transform;
  std::vector<std::string> notes;  ///< what was done with altitudes and what each format drops
};

/// Converts a validated mission with the map's transform. Throws InvalidArgument (validate()).
GeoMission georeference(const Mission& mission, const GeoTransform& transform);

/// QGroundControl plan (JSON): takeoff, one waypoint per path vertex after the start, land or RTL,
/// geofence polygons (2D: their altitude bands are dropped, see notes).
std::string qgcPlanJson(const GeoMission& m);
/// "QGC WPL 110" text (tab-separated; home as item 0) for Mission Planner. No geofence.
std::string qgcWplText(const GeoMission& m);
/// RFC 7946 FeatureCollection: the path (LineString), its waypoints (Points), the zones (Polygons,
/// closed counter-clockwise rings). Properties name the altitude reference.
std::string pathGeoJson(const GeoMission& m);
/// KML 2.2 document: the path as a LineString, the waypoints and the zones as Placemarks.
std::string pathKml(const GeoMission& m);

}  // namespace torrt
