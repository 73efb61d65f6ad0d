// The MAVLink mission files: QGroundControl's .plan (JSON) and the "QGC WPL 110" text format.
// Both hold the same items: takeoff to the start's altitude above home, one waypoint per path
// vertex after the start, then land at the goal or return to launch.
#include "torrt/geo/mission.hpp"

#include "geo/geo_format.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace torrt {
namespace {

using namespace geo_detail;  // fixed, rounded, kDegreeDecimals, kMetreDecimals, ...
using Json = nlohmann::ordered_json;

// MAV_CMD and MAV_FRAME numbers (MAVLink common.xml).
constexpr int kCmdWaypoint = 16;
constexpr int kCmdReturnToLaunch = 20;
constexpr int kCmdLand = 21;
constexpr int kCmdTakeoff = 22;
constexpr int kFrameGlobal = 0;             // altitude above mean sea level
constexpr int kFrameMission = 2;            // no coordinate
constexpr int kFrameGlobalRelativeAlt = 3;  // altitude relative to home
constexpr int kMavTypeQuadrotor = 2;
// QGroundControl's AltMode (QGroundControlQmlGlobal): 1 relative, 2 absolute.
constexpr int kQgcAltitudeRelative = 1;
constexpr int kQgcAltitudeAbsolute = 2;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One mission item, common to both formats. NaN params mean "unset" (null in JSON).
struct Item {
  int command = kCmdWaypoint;
  int frame = kFrameGlobalRelativeAlt;
  double params[7] = {0, 0, 0, kNaN, 0, 0, 0};
  bool has_coordinate = true;
};

std::vector<Item> missionItems(const GeoMission& m) {
  const int frame = m.altitude_frame == AltitudeFrame::Msl ? kFrameGlobal : kFrameGlobalRelativeAlt;
  const auto at = [&](int command, const GeoWaypoint& w, double alt) {
    Item it;
    it.command = command;
    it.frame = frame;
    it.params[4] = w.ll.lat_deg;
    it.params[5] = w.ll.lon_deg;
    it.params[6] = alt;
    return it;
  };
  std::vector<Item> items;
  const GeoWaypoint& start = m.waypoints.front();
  items.push_back(at(kCmdTakeoff, start, geo_detail::missionAltitude(m, start)));
  for (std::size_t i = 1; i < m.waypoints.size(); ++i) {
    Item it = at(kCmdWaypoint, m.waypoints[i], geo_detail::missionAltitude(m, m.waypoints[i]));
    it.params[1] = m.acceptance_radius_m;
    items.push_back(it);
  }
  if (m.end == MissionEnd::Land) {
    // The autopilot descends until it detects the ground; the altitude is not used.
    Item land = at(kCmdLand, m.waypoints.back(), 0.0);
    land.frame = kFrameGlobalRelativeAlt;
    items.push_back(land);
  } else {
    Item rtl;
    rtl.command = kCmdReturnToLaunch;
    rtl.frame = kFrameMission;
    rtl.params[3] = 0.0;
    rtl.has_coordinate = false;
    items.push_back(rtl);
  }
  return items;
}

Json number(double v, int decimals) { return std::isnan(v) ? Json(nullptr) : Json(rounded(v, decimals)); }

Json itemJson(const Item& it, int jump_id) {
  Json j = Json::object();
  if (it.has_coordinate) {
    j["AMSLAltAboveTerrain"] = nullptr;
    j["Altitude"] = number(it.params[6], kMetreDecimals);
    j["AltitudeMode"] = it.frame == kFrameGlobal ? kQgcAltitudeAbsolute : kQgcAltitudeRelative;
  }
  j["autoContinue"] = true;
  j["command"] = it.command;
  j["doJumpId"] = jump_id;
  j["frame"] = it.frame;
  Json params = Json::array();
  for (int k = 0; k < 7; ++k) {
    params.push_back(number(it.params[k], (k == 4 || k == 5) ? kDegreeDecimals : kMetreDecimals));
  }
  j["params"] = params;
  j["type"] = "SimpleItem";
  return j;
}

Json geoFenceJson(const GeoMission& m) {
  Json polygons = Json::array();
  for (const GeoZone& z : m.zones) {
    Json ring = Json::array();
    for (const LonLat& ll : z.ring) {  // QGC polygons are [lat, lon] and not closed
      ring.push_back(Json::array({rounded(ll.lat_deg, kDegreeDecimals), rounded(ll.lon_deg, kDegreeDecimals)}));
    }
    polygons.push_back(Json{{"inclusion", z.kind == ZoneKind::Inclusion}, {"polygon", ring}, {"version", 1}});
  }
  return Json{{"circles", Json::array()}, {"polygons", polygons}, {"version", 2}};
}

}  // namespace

std::string qgcPlanJson(const GeoMission& m) {
  const bool msl = m.altitude_frame == AltitudeFrame::Msl;
  Json items = Json::array();
  int jump_id = 1;
  for (const Item& it : missionItems(m)) {
    items.push_back(itemJson(it, jump_id++));
  }
  Json mission = Json::object();
  mission["cruiseSpeed"] = rounded(m.cruise_speed_mps, kMetreDecimals);
  mission["firmwareType"] = static_cast<int>(m.autopilot);
  mission["globalPlanAltitudeMode"] = msl ? kQgcAltitudeAbsolute : kQgcAltitudeRelative;
  mission["hoverSpeed"] = rounded(m.hover_speed_mps, kMetreDecimals);
  mission["items"] = items;
  // Home's altitude is above mean sea level in QGC: null (unknown) unless the datum converts.
  mission["plannedHomePosition"] =
      Json::array({rounded(m.home.ll.lat_deg, kDegreeDecimals), rounded(m.home.ll.lon_deg, kDegreeDecimals),
                   number(m.home.alt_msl_m, kMetreDecimals)});
  mission["vehicleType"] = kMavTypeQuadrotor;
  mission["version"] = 2;

  Json plan = Json::object();
  plan["fileType"] = "Plan";
  plan["geoFence"] = geoFenceJson(m);
  plan["groundStation"] = "QGroundControl";
  plan["mission"] = mission;
  plan["rallyPoints"] = Json{{"points", Json::array()}, {"version", 2}};
  plan["version"] = 1;
  return plan.dump(4) + "\n";
}

std::string qgcWplText(const GeoMission& m) {
  std::string out = "QGC WPL 110\n";
  const auto line = [&out](int index, bool current, const Item& it) {
    out += std::to_string(index) + '\t' + (current ? "1" : "0") + '\t' + std::to_string(it.frame) + '\t' +
           std::to_string(it.command);
    for (int k = 0; k < 7; ++k) {
      const double v = std::isnan(it.params[k]) ? 0.0 : it.params[k];  // the text format has no NaN
      out += '\t' + fixed(v, (k == 4 || k == 5) ? kDegreeDecimals : kMetreDecimals);
    }
    out += "\t1\n";
  };
  // Item 0 is home: above mean sea level where the datum converts, else 0 m relative to home.
  Item home;
  home.frame = std::isnan(m.home.alt_msl_m) ? kFrameGlobalRelativeAlt : kFrameGlobal;
  home.params[3] = 0.0;
  home.params[4] = m.home.ll.lat_deg;
  home.params[5] = m.home.ll.lon_deg;
  home.params[6] = std::isnan(m.home.alt_msl_m) ? 0.0 : m.home.alt_msl_m;
  line(0, true, home);
  int index = 1;
  for (const Item& it : missionItems(m)) {
    line(index++, false, it);
  }
  return out;
}

}  // namespace torrt
