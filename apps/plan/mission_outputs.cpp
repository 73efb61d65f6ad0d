#include "plan/mission_outputs.hpp"

#include "common/map_flags.hpp"
#include "common/outputs.hpp"
#include "plan/mission_route.hpp"
#include "torrt/analysis/ground.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"
#include "torrt/io/report_json.hpp"
#include "torrt/collision/checker_options.hpp"
#include "torrt/collision/zones.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <cmath>
#include <memory>

namespace torrt::cli {
namespace {

std::string crsShown(const std::string& crs) { return printableExcerpt(crs, 60); }

Json reportJson(const GeoTransformReport& r) {
  Json j = Json::object();
  j.set("source_crs", r.source_crs);
  j.set("source_crs_name", r.source_crs_name);
  j.set("target_crs", r.target_crs);
  j.set("crs_unit_m", r.crs_unit_m);
  j.set("horizontal_operation", r.horizontal_operation);
  j.set("horizontal_definition", r.horizontal_definition);
  j.set("horizontal_accuracy_m", r.horizontal_accuracy_m >= 0 ? Json(r.horizontal_accuracy_m) : Json());
  j.set("horizontal_ballpark", r.horizontal_ballpark);
  j.set("absolute_altitude", r.absolute_altitude);
  j.set("vertical_operation", r.vertical_operation.empty() ? Json() : Json(r.vertical_operation));
  j.set("vertical_accuracy_m",
        r.absolute_altitude && r.vertical_accuracy_m >= 0 ? Json(r.vertical_accuracy_m) : Json());
  j.set("ellipsoid_operation", r.ellipsoid_operation.empty() ? Json() : Json(r.ellipsoid_operation));
  j.set("ellipsoid_accuracy_m",
        r.absolute_altitude && r.ellipsoid_accuracy_m >= 0 ? Json(r.ellipsoid_accuracy_m) : Json());
  j.set("vertical_note", r.vertical_note);
  return j;
}

// A GeoTransform, with PROJ's complaint turned into a one-line error naming where the CRS came from.
GeoTransform transformOrThrow(const std::string& crs, const std::string& source, const Vec3& at) {
  try {
    return GeoTransform(crs, at);
  } catch (const InvalidArgument& e) {
    throw UsageError(source + ": CRS '" + crsShown(crs) + "' cannot be used: " + e.what());
  }
}

// lon,lat,height given on the command line -> map metres.
Vec3 fromGiven(const GeoTransform& t, const Vec3& given, const char* flag) {
  if (!(std::fabs(given.x()) <= 180.0) || !(std::fabs(given.y()) <= 90.0))
    throw UsageError(std::string(flag) + ": " + formatVec(given) +
                     " is not lon,lat,alt (--coords lonlat: longitude in [-180, 180], latitude in [-90, 90])");
  try {
    return t.fromLonLat(LonLat{given.x(), given.y()}, given.z());
  } catch (const InvalidArgument& e) {
    throw UsageError(std::string(flag) + ": " + formatVec(given) + ": " + e.what());
  }
}

// The zones in the map's local frame, for the checker.
std::vector<PrismZone> localZones(const std::vector<MapZone>& zones, const Vec3& offset) {
  std::vector<PrismZone> out;
  for (const MapZone& z : zones) {
    PrismZone pz;
    pz.inclusion = z.kind == ZoneKind::Inclusion;
    for (const auto& v : z.ring_m) pz.ring_m.emplace_back(v.x() - offset.x(), v.y() - offset.y());
    pz.min_z_m = z.min_alt_m - offset.z();
    pz.max_z_m = z.max_alt_m - offset.z();
    pz.name = z.name;
    out.push_back(std::move(pz));
  }
  return out;
}

}  // namespace

std::vector<FlagSpec> withMissionFlags(std::vector<FlagSpec> flags) {
  const std::vector<FlagSpec> mission = {
      {"crs", "CRS",
       "the map's CRS: EPSG:N, EPSG:H+V, WKT or a PROJ string (default: the map file's, e.g. LAS); "
       "writes the mission files"},
      {"map-offset", "X,Y,Z",
       "added to the map file's coordinates to give the CRS's (a file stored with a local offset)"},
      {"coords", "KIND",
       "map (default: --start/--goal in the map's frame) or lonlat (lon,lat,alt: WGS84 degrees, "
       "alt a map height)"},
      {"position-uncertainty", "M", "GNSS position uncertainty the exported legs keep on top of S [m] (default 2.5)"},
      {"acceptance-radius", "M", "waypoint acceptance radius of the mission files [m], kept on top of S (default 1)"},
      {"mission-end", "KIND", "land (default: land at the goal) or rtl (return to launch)"},
      {"altitude-frame", "KIND", "relative (default: above home) or msl (only where the map's heights convert)"},
      {"autopilot", "KIND", "px4 (default), ardupilot or generic: the mission's firmwareType"},
      {"home", "X,Y,Z",
       "the take-off point the mission's altitudes are relative to (map frame, or lon,lat,alt with "
       "--coords lonlat; default: the ground around the start, docs/missions.md)"},
      {"geofence", "FILE",
       "GeoJSON keep-out/keep-in zones (Polygon/MultiPolygon; properties type, min_alt_m, "
       "max_alt_m, name): obstacles of the certified checker, and the mission's geoFence"},
  };
  auto at = std::find_if(flags.begin(), flags.end(), [](const FlagSpec& f) { return f.name == "out"; });
  at = flags.insert(at, mission.begin(), mission.end()) + static_cast<std::ptrdiff_t>(mission.size());
  const std::vector<FlagSpec> route = routeFlags();
  flags.insert(at, route.begin(), route.end());
  return flags;
}

MissionSettings parseMissionSettings(const Args& args) {
  MissionSettings s;
  s.crs = args.str("crs");
  if (args.has("crs") && s.crs.empty()) throw UsageError("--crs: empty CRS");
  if (args.has("map-offset")) s.map_offset = args.vec3("map-offset");
  const std::string coords = args.str("coords", "map");
  if (coords != "map" && coords != "lonlat") throw UsageError("--coords: '" + coords + "' is not map or lonlat");
  s.lonlat = coords == "lonlat";
  s.position_uncertainty_m = args.num("position-uncertainty", s.position_uncertainty_m);
  if (s.position_uncertainty_m < 0 || s.position_uncertainty_m > 100)
    throw UsageError("--position-uncertainty: " + args.str("position-uncertainty") + " m is not in [0, 100]");
  s.acceptance_radius_m = args.num("acceptance-radius", s.acceptance_radius_m);
  if (!(s.acceptance_radius_m > 0) || s.acceptance_radius_m > 100)
    throw UsageError("--acceptance-radius: " + args.str("acceptance-radius") + " m is not in (0, 100]");
  const std::string end = args.str("mission-end", "land");
  if (end != "land" && end != "rtl") throw UsageError("--mission-end: '" + end + "' is not land or rtl");
  s.end = end == "rtl" ? MissionEnd::ReturnToLaunch : MissionEnd::Land;
  const std::string frame = args.str("altitude-frame", "relative");
  if (frame != "relative" && frame != "msl")
    throw UsageError("--altitude-frame: '" + frame + "' is not relative or msl");
  s.msl = frame == "msl";
  const std::string ap = args.str("autopilot", "px4");
  if (ap == "px4")
    s.autopilot = Autopilot::Px4;
  else if (ap == "ardupilot")
    s.autopilot = Autopilot::ArduPilot;
  else if (ap == "generic")
    s.autopilot = Autopilot::Generic;
  else
    throw UsageError("--autopilot: '" + ap + "' is not px4, ardupilot or generic");
  s.geofence = args.str("geofence");
  if (args.has("geofence") && s.geofence.empty()) throw UsageError("--geofence: empty file name");
  if (args.has("home")) s.home = args.vec3("home");
  return s;
}

MapViews loadPlanMapViews(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                          const MapReadOptions& read_options, const MissionSettings& settings, RawCloud* file_info) {
  return loadMapViewsWithOffset(paths, cleaning, read_options, settings.map_offset, file_info);
}

std::optional<PlanMission> PlanMission::make(const MissionSettings& settings, const RawCloud& file_info,
                                             const PointCloudMap& map, Vec3& start_given, Vec3& goal_given) {
  const bool from_flag = !settings.crs.empty();
  const std::string crs = from_flag ? settings.crs : file_info.crs;
  if (crs.empty()) {
    if (settings.lonlat)
      throw UsageError("--coords lonlat: the map's CRS is unknown (the map file states none): give --crs");
    if (!settings.geofence.empty())
      throw UsageError("--geofence: the map's CRS is unknown (the map file states none): give --crs");
    return std::nullopt;
  }
  const std::string source = from_flag ? "--crs" : "map " + printableExcerpt(map.source(), 200);
  Json given = Json::object();
  if (settings.lonlat) {
    given.set("coords", "lonlat (longitude, latitude [deg], map height [m])");
    given.set("start", vecJson(start_given));
    given.set("goal", vecJson(goal_given));
    // The operation is chosen at the start: find the start with the one chosen at the map's centre,
    // then convert both ends with the start's.
    const Aabb& b = map.bounds();
    const GeoTransform centre = transformOrThrow(crs, source, map.toFile(0.5 * (b.min_m + b.max_m)));
    const Vec3 start_guess = fromGiven(centre, start_given, "--start");
    const GeoTransform at_start = transformOrThrow(crs, source, start_guess);
    start_given = fromGiven(at_start, start_given, "--start");
    goal_given = fromGiven(at_start, goal_given, "--goal");
  }
  PlanMission m(settings, transformOrThrow(crs, source, start_given));
  if (settings.home) {
    m.home_given_ = *settings.home;
    if (settings.lonlat) {
      given.set("home", vecJson(*settings.home));
      m.home_given_ = fromGiven(m.transform_, *settings.home, "--home");
    }
  }
  m.crs_source_ = from_flag ? "--crs" : "map file";
  m.given_ = given;
  const GeoTransformReport& r = m.transform_.report();
  m.accuracy_m_ = r.horizontal_accuracy_m > 0 ? r.horizontal_accuracy_m : 0.0;
  m.margin_m_ = settings.position_uncertainty_m + settings.acceptance_radius_m + m.accuracy_m_;
  if (!settings.geofence.empty()) {
    m.zones_ = readGeofenceGeoJson(readTextFile(settings.geofence, "geofence"), settings.geofence);
    if (m.zones_.empty()) throw IoError(settings.geofence + ": no Polygon or MultiPolygon zone");
    try {
      m.map_zones_ = zonesToMap(m.zones_, m.transform_);
    } catch (const InvalidArgument& e) {
      throw IoError(settings.geofence + ": a zone does not convert to the map's CRS: " + e.what());
    }
  }
  return m;
}

CheckerPtr PlanMission::plannerChecker(const MapPtr& map, CheckerOptions options, const Vec3& start_m,
                                       const Vec3& goal_m) const {
  // The --geofence zones first (their indices name them below), then any the options hold (holes).
  const std::vector<PrismZone> fence = localZones(map_zones_, map->offset());
  options.zones.insert(options.zones.begin(), fence.begin(), fence.end());
  const double required = options.safe_distance_m + margin_m_;
  for (const auto& [p, flag] : {std::pair<Vec3, const char*>{start_m, "--start"}, {goal_m, "--goal"}}) {
    const ZoneProximity zp = zoneProximity(fence, map->toLocal(p));
    if (zp.zone < 0 || zp.clearance_m >= required) continue;
    const MapZone& z = map_zones_[static_cast<std::size_t>(zp.zone)];
    const std::string zone = std::string(z.kind == ZoneKind::Inclusion ? "inclusion" : "exclusion") + " zone " +
                             std::to_string(zp.zone) + (z.name.empty() ? "" : " '" + z.name + "'") + " of " +
                             settings_.geofence;
    if (zp.inside && z.kind == ZoneKind::Inclusion)
      throw UsageError(std::string(flag) + " " + formatVec(p) + " is outside every inclusion zone of " +
                       settings_.geofence);
    if (zp.inside) throw UsageError(std::string(flag) + " " + formatVec(p) + " is inside " + zone);
    throw UsageError(std::string(flag) + " " + formatVec(p) + " is " + formatNumber(zp.clearance_m) + " m from " +
                     (z.kind == ZoneKind::Inclusion ? "the edge of " : "") + zone +
                     ", closer than S + margin = " + formatNumber(required) + " m");
  }
  auto checker = makeKdTreeChecker(map, options);
  return std::make_shared<const CollisionChecker>(checker->inflated(margin_m_));
}

namespace {
// The formats that can carry classes (LAS, PLY with a classification property).
bool mayCarryClasses(const std::string& path) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".las" || ext == ".ply";
}
}  // namespace

std::string PlanMission::chooseHome(const PointCloudMap& map, const std::vector<std::string>& paths,
                                    const MapReadOptions& read_options, const Vec3& start_local) {
  const Vec3 start = map.toFile(start_local);
  if (settings_.home) {
    home_m_ = home_given_;
    home_rule_ = "--home";
    home_how_ = "given by --home";
  } else {
    GroundEstimate g;
    // The ground class of classified files, read again around the start (the map keeps no
    // classes); a file without classes leaves the estimated rule.
    const bool classified = !paths.empty() && std::all_of(paths.begin(), paths.end(), mayCarryClasses);
    if (classified) try {
        MapReadOptions o = read_options;
        o.keep_classes = {2};
        o.drop_classes.clear();
        o.classes_requested = true;
        o.progress = false;
        const double r = 16.0;
        const Vec3 shift = settings_.map_offset.value_or(Vec3::Zero());
        const double inf = std::numeric_limits<double>::infinity();
        o.crop = Aabb(Vec3(start.x() - r, start.y() - r, -inf) - Vec3(shift.x(), shift.y(), 0),
                      Vec3(start.x() + r, start.y() + r, inf) - Vec3(shift.x(), shift.y(), 0));
        RawCloud ground = readPointCloudFiles(paths, o);
        for (Vec3& p : ground.points) p += shift;
        g = classifiedGround(ground.points, start.x(), start.y());
      } catch (const IoError&) {  // a PLY without a classification property: no ground class
        g = GroundEstimate{};
      }
    if (!g.found) {
      g = estimatedGround(map.points(), start_local.x(), start_local.y());
      if (g.found) g.z_m = map.toFile(Vec3(0, 0, g.z_m)).z();
    }
    if (!g.found)
      throw UsageError("--start: " + formatVec(start) +
                       ": too few map points within 64 m to find the ground (home); "
                       "give --home X,Y,Z");
    home_m_ = Vec3(start.x(), start.y(), g.z_m);
    home_rule_ = g.rule;
    home_how_ = g.description + " around the start";
  }
  start_above_home_m_ = start.z() - home_m_.z();
  if (!(start_above_home_m_ > 0.0))
    throw UsageError("--start: " + formatVec(start) + " is not above home " + formatVec(home_m_) + " (" + home_how_ +
                     "); give --home X,Y,Z");
  char b[96];
  std::snprintf(b, sizeof b, "; the start is %.2f m above it", start_above_home_m_);
  return "home " + formatVec(home_m_) + " (" + home_rule_ + ": " + home_how_ + ")" + b;
}

std::vector<std::string> PlanMission::write(OutputSet& outputs, Json& plan, const PointCloudMap& map,
                                            const Path& waypoints, const SmoothingResult& sm, double safe_distance_m,
                                            double legs_clearance_m) const {
  const double required = safe_distance_m + margin_m_;
  if (!(legs_clearance_m >= required))
    throw std::runtime_error("mission legs keep " + formatNumber(legs_clearance_m) + " m, below the required " +
                             formatNumber(required) + " m");
  Mission mission;
  for (const Vec3& p : waypoints) mission.waypoints_m.push_back(map.toFile(p));
  mission.home_height_m = home_m_.z();
  mission.home_x_m = home_m_.x();
  mission.home_y_m = home_m_.y();
  for (const GroundEstimate& e : estimatedGround(map.points(), waypoints))
    mission.ground_heights_m.push_back(e.found ? map.toFile(Vec3(0, 0, e.z_m)).z()
                                               : std::numeric_limits<double>::quiet_NaN());
  const double cruise = sm.duration_s > 0 ? sm.trajectory_length_m / sm.duration_s : sm.max_speed_mps;
  mission.cruise_speed_mps = cruise > 0 ? cruise : 1.0;
  mission.hover_speed_mps = mission.cruise_speed_mps;
  mission.acceptance_radius_m = settings_.acceptance_radius_m;
  mission.end = settings_.end;
  mission.absolute_altitude = settings_.msl;
  mission.autopilot = settings_.autopilot;
  mission.name = "torrt mission: " + printableExcerpt(map.source(), 200);
  mission.zones = zones_;
  const GeoMission g = georeference(mission, transform_);

  outputs.add(out::kMissionPlan, qgcPlanJson(g));
  outputs.add(out::kMissionWaypoints, qgcWplText(g));
  outputs.add(out::kPathGeoJson, pathGeoJson(g));
  outputs.add(out::kPathKml, pathKml(g));

  const GeoTransformReport& r = transform_.report();
  Json j = Json::object();
  j.set("crs", r.source_crs);
  j.set("crs_from", crs_source_);
  if (settings_.map_offset) j.set("map_offset_m", vecJson(*settings_.map_offset));
  if (given_.size()) j.set("given", given_);
  j.set("transform", reportJson(r));
  j.set("altitude_frame", g.altitude_frame == AltitudeFrame::Msl ? "msl" : "relative_to_home");
  j.set("altitude_frame_requested", settings_.msl ? "msl" : "relative_to_home");
  Json home = Json::object();
  home.set("map_m", vecJson(home_m_));
  home.set("rule", home_rule_);
  home.set("how", home_how_);
  home.set("start_above_home_m", start_above_home_m_);
  home.set("note",
           "the mission's relative altitudes are heights above home: take off there, at that height "
           "(docs/missions.md); --home X,Y,Z names another take-off point");
  home.set("lat_deg", g.home.ll.lat_deg);
  home.set("lon_deg", g.home.ll.lon_deg);
  home.set("alt_msl_m", std::isfinite(g.home.alt_msl_m) ? Json(g.home.alt_msl_m) : Json());
  j.set("home", home);
  Json margin = Json::object();
  margin.set("safe_distance_m", safe_distance_m);
  margin.set("position_uncertainty_m", settings_.position_uncertainty_m);
  margin.set("acceptance_radius_m", settings_.acceptance_radius_m);
  margin.set("transform_accuracy_m", accuracy_m_);
  margin.set("required_clearance_m", required);
  margin.set("legs_min_clearance_m", legs_clearance_m);
  margin.set("rule",
             "the planner and the exported legs keep S + position uncertainty + acceptance radius + the "
             "operation's stated accuracy; a vehicle within its acceptance radius of a waypoint and within its "
             "position uncertainty of its estimate keeps S from the map along every leg");
  j.set("clearance", margin);
  if (!zones_.empty()) {
    // A lower bound on the distance of the legs and of the trajectory from the zones' forbidden
    // set: sampled, less half the largest spacing (the distance is 1-Lipschitz).
    const std::vector<PrismZone> local = localZones(map_zones_, map.offset());
    constexpr double kSpacing = 0.01;
    double legs = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
      const double len = (waypoints[i + 1] - waypoints[i]).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / kSpacing)));
      for (int k = 0; k <= n; ++k)
        legs = std::min(legs, zoneClearance(local, waypoints[i] + (waypoints[i + 1] - waypoints[i]) * (double(k) / n)));
    }
    legs -= 0.5 * kSpacing;
    const std::vector<FlatState> samples = sm.trajectory.sample(0.01);
    double traj = std::numeric_limits<double>::infinity(), gap = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      traj = std::min(traj, zoneClearance(local, samples[i].p_w_m));
      if (i) gap = std::max(gap, (samples[i].p_w_m - samples[i - 1].p_w_m).norm());
    }
    traj -= 0.5 * gap;
    Json zones = Json::array();
    for (std::size_t i = 0; i < zones_.size(); ++i) {
      Json z = Json::object();
      z.set("index", i);
      z.set("name", zones_[i].name);
      z.set("type", zones_[i].kind == ZoneKind::Inclusion ? "inclusion" : "exclusion");
      z.set("vertices", zones_[i].ring.size());
      z.set("min_alt_m", zones_[i].min_alt_m);  // non-finite (unbounded) is written as null
      z.set("max_alt_m", zones_[i].max_alt_m);
      zones.push(z);
    }
    Json fence = Json::object();
    fence.set("file", settings_.geofence);
    fence.set("zones", zones);
    fence.set("legs_min_clearance_m", legs);
    fence.set("trajectory_min_clearance_m", traj);
    fence.set("rule",
              "zones are obstacles of the certified checker: the legs and the trajectory keep S + margin "
              "outside every exclusion prism and inside the inclusion prisms; the clearances are lower bounds "
              "(sampled every 0.01 m on the legs and at 100 Hz on the trajectory, less half the spacing)");
    j.set("geofence", fence);
  }
  j.set("cruise_speed_mps", mission.cruise_speed_mps);
  j.set("end", settings_.end == MissionEnd::Land ? "land" : "rtl");
  j.set("waypoints", waypoints.size());
  Json notes = Json::array();
  for (const std::string& n : g.notes) notes.push(n);
  if (r.horizontal_accuracy_m < 0)
    notes.push("horizontal: PROJ states no accuracy for '" + r.horizontal_operation +
               "': the margin holds none for it");
  notes.push(
      "takeoff (the climb from home to the start) and landing (the descent below the goal) or the "
      "return to launch are flown by the autopilot outside the certified legs");
  j.set("notes", notes);
  Json files = Json::array();
  for (const std::string& f : missionOutputNames()) files.push(f);
  j.set("files", files);
  plan.set("mission", j);
  std::vector<std::string> warnings;
  if (settings_.msl && g.altitude_frame != AltitudeFrame::Msl)
    warnings.push_back("--altitude-frame msl: the map's heights do not convert to mean sea level offline (" +
                       r.vertical_note + "): the mission files use altitudes relative to home");
  return warnings;
}

std::vector<std::string> missionOutputNames() {
  return {out::kMissionPlan, out::kMissionWaypoints, out::kPathGeoJson, out::kPathKml};
}

}  // namespace torrt::cli
