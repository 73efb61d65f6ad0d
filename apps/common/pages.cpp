#include "common/pages.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/types.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/scene_generator.hpp"

#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>

namespace torrt::cli {

std::string fixed2(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f%s", v, unit);
  return buf;
}

namespace {

SceneHtmlPolyline line(const std::string& name, Path points, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  SceneHtmlPolyline l;
  l.name = name;
  l.points_m = std::move(points);
  l.r = r;
  l.g = g;
  l.b = b;
  return l;
}

/// The string value of "key" at or after `from` in JSON text written by torrt's writer ("" if
/// absent); no escapes are decoded, so a value holding a quote or backslash is refused ("").
std::string stringAfter(const std::string& json, const std::string& key, std::size_t from) {
  const std::string k = "\"" + key + "\": \"";
  const auto b = json.find(k, from);
  if (b == std::string::npos) return "";
  const auto e = json.find('"', b + k.size());
  const std::string v = e == std::string::npos ? "" : json.substr(b + k.size(), e - b - k.size());
  return v.find('\\') == std::string::npos ? v : "";
}

double numberAfter(const std::string& json, const std::string& key, std::size_t from) {
  const std::string k = "\"" + key + "\": ";
  const auto b = json.find(k, from);
  if (b == std::string::npos) return 0.0;
  return std::strtod(json.c_str() + b + k.size(), nullptr);
}

}  // namespace

PlanFolderMap planFolderMap(const std::string& plan_dir) {
  PlanFolderMap out;
  const std::filesystem::path plan_json = std::filesystem::path(plan_dir.empty() ? "." : plan_dir) / "plan.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(plan_json, ec)) {
    out.note = "none (no --map and no plan.json beside the trajectory)";
    return out;
  }
  std::string json;
  try {
    json = readTextFile(plan_json.string(), "plan.json");
  } catch (const Error& e) {
    out.note = std::string("none (") + e.what() + ")";
    return out;
  }
  const auto map_at = json.find("\"map\": {"), analysis_at = json.find("\"analysis\": {");
  const std::string source = map_at == std::string::npos ? "" : stringAfter(json, "source", map_at);
  out.safe_distance_m = analysis_at == std::string::npos ? 0.0 : numberAfter(json, "safe_distance_m", analysis_at);
  if (source.empty()) {
    out.note = "none (" + plan_json.string() + " names no map source)";
    return out;
  }
  try {
    out.map = source == kDefaultMapName
                  ? PointCloudMap::fromPoints(generateCampus(), CleaningOptions{}, kDefaultMapName)
                  : loadMap(source);
    out.note = source + ", from " + plan_json.string() + " (display only: --map reports the clearance)";
  } catch (const Error& e) {
    out.note = "none (" + plan_json.string() + " names " + source + ": " + e.what() + ")";
  }
  return out;
}

std::optional<Vec3> planFolderMapOffset(const std::string& plan_dir) {
  const std::filesystem::path plan_json = std::filesystem::path(plan_dir.empty() ? "." : plan_dir) / "plan.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(plan_json, ec)) return std::nullopt;
  std::string json;
  try {
    json = readTextFile(plan_json.string(), "plan.json");
  } catch (const Error&) {
    return std::nullopt;
  }
  const std::string key = "\"map_offset_m\": [";
  const auto at = json.find(key);
  if (at == std::string::npos) return std::nullopt;
  Vec3 v;
  const char* c = json.c_str() + at + key.size();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(c, &end);
    if (end == c || !std::isfinite(v[i])) return std::nullopt;
    c = end;
    while (*c == ',' || *c == ' ' || *c == '\n') ++c;
  }
  return v;
}

std::string planSceneHtml(const PlanPage& p) {
  const PointCloudMap& map = *p.map;
  const PlanResult& res = *p.plan;
  const SmoothingResult& sm = *p.smoothing;
  SceneHtml s;
  s.title = "torrt_plan: " + map.source();
  s.map_cloud = p.cloud;
  if (!p.cloud) s.map_points_m = map.points();
  s.map_offset_m = map.offset();
  Path traj;
  for (const FlatState& f : sm.trajectory.sample(0.05)) traj.push_back(f.p_w_m);
  s.polylines.push_back(line("RRT path (" + std::to_string(res.path.size()) + " points)", res.path, 255, 60, 60));
  s.polylines.push_back(line("waypoints (" + std::to_string(sm.waypoints.size()) + ")", sm.waypoints, 40, 90, 255));
  s.polylines.push_back(line("trajectory", traj, 40, 220, 40));
  if (!res.path.empty()) {
    s.start_m = res.path.front();
    s.goal_m = res.path.back();
  }
  const Vec3 start = map.toFile(res.path.front()), goal = map.toFile(res.path.back());
  s.stats = {
      {"start [m]", fixed2(start.x()) + ", " + fixed2(start.y()) + ", " + fixed2(start.z())},
      {"goal [m]", fixed2(goal.x()) + ", " + fixed2(goal.y()) + ", " + fixed2(goal.z())},
      {"RRT path length", fixed2(res.length_m, " m")},
      {"waypoint path length", fixed2(pathLength(sm.waypoints), " m")},
      {"trajectory", fixed2(sm.trajectory_length_m, " m") + " in " + fixed2(sm.duration_s, " s")},
      {"straight line", fixed2((res.path.back() - res.path.front()).norm(), " m")},
      {"min clearance (waypoints)", fixed2(p.waypoint_clearance_m, " m")},
      {"min clearance (RRT path)", fixed2(p.rrt_clearance_m, " m")},
      {"min clearance (trajectory)", fixed2(p.trajectory_clearance_m, " m")},
      {"safe distance S", fixed2(p.analysis->safe_distance_m, " m")},
      {"StepSize", fixed2(p.analysis->step_size_m, " m")},
      {"max speed / accel", fixed2(sm.max_speed_mps, " m/s") + " / " + fixed2(sm.max_accel_mps2, " m/s2")},
      {"planner", p.planner + ", " + std::to_string(res.iterations) + " iterations, seed " + std::to_string(res.seed)},
  };
  s.zones = p.zones;
  s.flights = p.flights;
  return sceneHtml(s);
}

std::string flightSceneHtml(const SimResult& result, const PointCloudMap* map, const std::string& title,
                            const std::vector<SceneHtmlStat>& extra) {
  SceneHtml s;
  SceneCloud cloud;
  s.title = title;
  const auto local = [&](const Vec3& p) { return map ? map->toLocal(p) : p; };
  if (map) {
    cloud = decimateScene(map->points(), s.max_map_points);
    s.map_cloud = &cloud;
    s.map_offset_m = map->offset();
  }
  Path planned;
  SceneHtmlFlight f;
  f.name = "flown";
  f.value_label = "tracking error [m]";
  for (const FlightSample& x : result.log) {
    planned.push_back(local(x.desired.p_w_m));
    f.t_s.push_back(x.t_s);
    f.position_m.push_back(local(x.state.p_w_m));
    f.value.push_back((x.state.p_w_m - x.desired.p_w_m).norm());
  }
  s.polylines.push_back(line("planned trajectory", planned, 40, 220, 40));
  if (!planned.empty()) {
    s.start_m = planned.front();
    s.goal_m = planned.back();
  }
  s.flights.push_back(f);
  const FlightMetrics& m = result.metrics;
  s.stats = {
      {"flight time", result.log.empty() ? "0.00 s" : fixed2(result.log.back().t_s - result.log.front().t_s, " s")},
      {"tracking error rms / max", fixed2(m.rms_position_error_m, " m") + " / " + fixed2(m.max_position_error_m, " m")},
      {"final error", fixed2(m.final_position_error_m, " m")},
      {"max speed", fixed2(m.max_speed_mps, " m/s")},
      {"max tilt", fixed2(m.max_tilt_rad * 180.0 / kPi, " deg")},
  };
  s.stats.insert(s.stats.end(), extra.begin(), extra.end());
  return sceneHtml(s);
}

}  // namespace torrt::cli
