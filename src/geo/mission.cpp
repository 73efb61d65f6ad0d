// Mission validation, geo-referencing and the writers' shared helpers.
#include "torrt/geo/mission.hpp"

#include "geo/geo_format.hpp"
#include "torrt/core/error.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>

namespace torrt {
namespace geo_detail {

std::string fixed(double v, int decimals) {
  const double r = rounded(v, decimals);
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, r == 0.0 ? 0.0 : r, std::chars_format::fixed, decimals);
  return std::string(buf, res.ptr);
}

double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no negative zero
}

std::string validUtf8(const std::string& s) {
  // nlohmann-json's serializer does the replacing; its parser returns the cleaned string.
  using nlohmann::json;
  return json::parse(json(s).dump(-1, ' ', false, json::error_handler_t::replace)).get<std::string>();
}

std::vector<LonLat> closedCounterClockwise(const std::vector<LonLat>& ring) {
  std::vector<LonLat> out = ring;
  double twice_area = 0.0;  // shoelace, positive when counter-clockwise
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const LonLat& a = ring[i];
    const LonLat& b = ring[(i + 1) % ring.size()];
    twice_area += a.lon_deg * b.lat_deg - b.lon_deg * a.lat_deg;
  }
  if (twice_area < 0.0) {
    out.assign(ring.rbegin(), ring.rend());
  }
  if (!out.empty()) {
    out.push_back(out.front());
  }
  return out;
}

double missionAltitude(const GeoMission& m, const GeoWaypoint& w) {
  return m.altitude_frame == AltitudeFrame::Msl ? w.alt_msl_m : w.alt_rel_home_m;
}

std::string altitudeFrameName(AltitudeFrame frame) {
  return frame == AltitudeFrame::Msl ? "above mean sea level (EGM96)" : "relative to home";
}

double bandRelativeToHome(const GeoMission& m, double map_height_m) {
  return std::isfinite(map_height_m) ? map_height_m - m.home_height_m : map_height_m;
}

}  // namespace geo_detail

void Mission::validate() const {
  if (waypoints_m.size() < 2) {
    throw InvalidArgument("Mission: needs at least 2 waypoints, got " + std::to_string(waypoints_m.size()));
  }
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    if (!waypoints_m[i].allFinite()) {
      throw InvalidArgument("Mission: waypoint " + std::to_string(i) + " is not finite");
    }
  }
  if (!std::isfinite(home_height_m)) {
    throw InvalidArgument("Mission: home_height_m is not finite");
  }
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InvalidArgument(std::string("Mission: ") + name + " must be > 0, got " + std::to_string(v));
    }
  };
  positive(cruise_speed_mps, "cruise_speed_mps");
  positive(hover_speed_mps, "hover_speed_mps");
  positive(acceptance_radius_m, "acceptance_radius_m");
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const GeoZone& z = zones[i];
    if (z.ring.size() < 3) {
      throw InvalidArgument("Mission: zone " + std::to_string(i) + " has " + std::to_string(z.ring.size()) +
                            " vertices (needs 3)");
    }
    if (std::isnan(z.min_alt_m) || std::isnan(z.max_alt_m) || z.min_alt_m > z.max_alt_m) {
      throw InvalidArgument("Mission: zone " + std::to_string(i) + " has min_alt_m > max_alt_m");
    }
  }
}

GeoMission georeference(const Mission& mission, const GeoTransform& transform) {
  mission.validate();
  GeoMission g;
  g.transform = transform.report();
  g.home_height_m = mission.home_height_m;
  g.cruise_speed_mps = mission.cruise_speed_mps;
  g.hover_speed_mps = mission.hover_speed_mps;
  g.acceptance_radius_m = mission.acceptance_radius_m;
  g.end = mission.end;
  g.autopilot = mission.autopilot;
  g.name = mission.name;
  g.zones = mission.zones;
  const bool absolute = transform.hasAbsoluteAltitude();
  g.has_ellipsoid_heights = absolute;
  g.altitude_frame = absolute && mission.absolute_altitude ? AltitudeFrame::Msl : AltitudeFrame::RelativeToHome;

  const auto convert = [&](const Vec3& p_m) {
    GeoWaypoint w;
    w.ll = transform.toLonLat(p_m);
    w.alt_rel_home_m = p_m.z() - mission.home_height_m;
    if (absolute) {
      w.alt_msl_m = transform.mslHeight(p_m);
      w.alt_ellipsoid_m = transform.ellipsoidHeight(p_m);
    }
    return w;
  };
  const Vec3& start = mission.waypoints_m.front();
  const bool home_xy = std::isfinite(mission.home_x_m) && std::isfinite(mission.home_y_m);
  g.home = convert(
      Vec3(home_xy ? mission.home_x_m : start.x(), home_xy ? mission.home_y_m : start.y(), mission.home_height_m));
  for (std::size_t i = 0; i < mission.waypoints_m.size(); ++i) {
    GeoWaypoint w = convert(mission.waypoints_m[i]);
    if (mission.ground_heights_m.size() == mission.waypoints_m.size())
      w.alt_above_ground_m = mission.waypoints_m[i].z() - mission.ground_heights_m[i];
    g.waypoints.push_back(w);
  }

  g.notes.push_back("altitudes: " + g.transform.vertical_note);
  if (mission.absolute_altitude && !absolute) {
    g.notes.push_back(
        "absolute altitudes were asked for but the datum does not convert: the mission "
        "files use altitudes relative to home (MAV_FRAME_GLOBAL_RELATIVE_ALT)");
  }
  g.notes.push_back("mission.plan, mission.waypoints: altitudes " + geo_detail::altitudeFrameName(g.altitude_frame));
  g.notes.push_back(absolute ? "path.kml: altitudeMode absolute (above mean sea level, EGM96); path.geojson: "
                               "heights above the WGS84 ellipsoid"
                             : "path.kml: altitudeMode relativeToGround with altitudes relative to home; "
                               "path.geojson: 2D positions, altitudes relative to home in the properties");
  for (std::size_t i = 0; i < g.zones.size(); ++i) {
    const GeoZone& z = g.zones[i];
    if (std::isfinite(z.min_alt_m) || std::isfinite(z.max_alt_m)) {
      g.notes.push_back("mission.plan: geofence polygon " + std::to_string(i) +
                        (z.name.empty() ? "" : " '" + z.name + "'") +
                        " lost its altitude band (QGroundControl fences are 2D)");
    }
  }
  if (!g.zones.empty()) {
    g.notes.push_back("mission.waypoints: carries no geofence (" + std::to_string(g.zones.size()) +
                      " zone(s) are in mission.plan, path.geojson and path.kml)");
  }
  if (g.transform.horizontal_ballpark) {
    g.notes.push_back("horizontal: '" + g.transform.horizontal_operation +
                      "' is a ballpark operation (no datum shift): positions may be metres to "
                      "hundreds of metres off");
  }
  return g;
}

}  // namespace torrt
