#include "torrt/io/scene_html.hpp"

#include "io/scene_html_assets.hpp"
#include "io/scene_html_data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/json.hpp"
#include "torrt/io/report_json.hpp"

#include <algorithm>
#include <optional>
#include <tuple>
#include <cmath>

namespace torrt {

namespace {

void requireFinite(const Vec3& p, const std::string& what) {
  if (!p.allFinite()) throw InvalidArgument("sceneHtml: " + what + " has a non-finite coordinate");
}

void validate(const SceneHtml& s) {
  if (s.max_map_points == 0) throw InvalidArgument("sceneHtml: max_map_points is 0");
  requireFinite(s.map_offset_m, "map_offset_m");
  if (s.start_m) requireFinite(*s.start_m, "start_m");
  if (s.goal_m) requireFinite(*s.goal_m, "goal_m");
  for (const auto& l : s.polylines)
    for (const Vec3& p : l.points_m) requireFinite(p, "polyline '" + l.name + "'");
  for (const auto& z : s.zones) {
    if (z.polygon_m.size() < 3)
      throw InvalidArgument("sceneHtml: zone '" + z.name + "' has " + std::to_string(z.polygon_m.size()) +
                            " vertices (needs >= 3)");
    if (!(z.z_max_m >= z.z_min_m) || !std::isfinite(z.z_min_m) || !std::isfinite(z.z_max_m))
      throw InvalidArgument("sceneHtml: zone '" + z.name + "' has z band [" + formatNumber(z.z_min_m) + ", " +
                            formatNumber(z.z_max_m) + "]");
    for (const auto& v : z.polygon_m)
      if (!v.allFinite()) throw InvalidArgument("sceneHtml: zone '" + z.name + "' has a non-finite vertex");
  }
  for (const auto& f : s.flights) {
    if (f.position_m.size() != f.t_s.size() || f.value.size() != f.t_s.size())
      throw InvalidArgument("sceneHtml: flight '" + f.name + "' has " + std::to_string(f.t_s.size()) + " times, " +
                            std::to_string(f.position_m.size()) + " positions and " + std::to_string(f.value.size()) +
                            " values");
    for (std::size_t i = 0; i < f.t_s.size(); ++i) {
      requireFinite(f.position_m[i], "flight '" + f.name + "'");
      if (!std::isfinite(f.t_s[i]) || (i > 0 && f.t_s[i] < f.t_s[i - 1]))
        throw InvalidArgument("sceneHtml: flight '" + f.name + "' time " + formatNumber(f.t_s[i]) + " at sample " +
                              std::to_string(i) + " is not finite or decreases");
    }
  }
}

/// JSON that is safe inside <script>: '<', '>' and '&' only occur inside JSON strings, where
/// their \u escapes mean the same, and "</script>" or "<!--" can then never appear.
std::string scriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size();) {
    std::size_t j = i;  // a run without them (all of the base64) goes in one append
    while (j < json.size() && json[j] != '<' && json[j] != '>' && json[j] != '&') ++j;
    out.append(json, i, j - i);
    if (j == json.size()) break;
    out += json[j] == '<' ? "\\u003c" : json[j] == '>' ? "\\u003e" : "\\u0026";
    i = j + 1;
  }
  return out;
}

std::string float32Base64(const Path& points, const Vec3& origin) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(points.size() * 12);
  for (const Vec3& p : points)
    for (int a = 0; a < 3; ++a) scene_html::appendFloat32(bytes, p[a] - origin[a]);
  return scene_html::base64(bytes);
}

std::string float32Base64(const std::vector<double>& values, double origin) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(values.size() * 4);
  for (double v : values) scene_html::appendFloat32(bytes, v - origin);
  return scene_html::base64(bytes);
}

/// The point the page draws around: the centre of the map (or of everything else if no map).
Vec3 displayOrigin(const SceneHtml& s, const std::vector<Vec3f>& map_points) {
  Aabb box = scene_html::boundsOf(map_points);
  if (box.empty()) {
    for (const auto& l : s.polylines)
      for (const Vec3& p : l.points_m) box.extend(p);
    for (const auto& f : s.flights)
      for (const Vec3& p : f.position_m) box.extend(p);
    if (s.start_m) box.extend(*s.start_m);
    if (s.goal_m) box.extend(*s.goal_m);
  }
  return box.empty() ? Vec3::Zero() : box.center();
}

/// The height range the map colours span: the 1st to 99th percentile of z, so that a few
/// outliers do not flatten the ramp.
std::pair<double, double> heightRange(const std::vector<Vec3f>& pts, double origin_z) {
  if (pts.empty()) return {0.0, 1.0};
  std::vector<float> z(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) z[i] = pts[i].z();
  const std::size_t lo = z.size() / 100, hi = z.size() - 1 - z.size() / 100;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(lo), z.end());
  const double z_lo = z[lo];
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(hi), z.end());
  const double z_hi = std::max(static_cast<double>(z[hi]), z_lo + 1e-3);
  return {z_lo - origin_z, z_hi - origin_z};
}

ScenePageMap pageMap(const std::vector<Vec3f>& points, const Vec3& origin) {
  scene_html::QuantisedCloud q = scene_html::quantise(points, origin);
  ScenePageMap m;
  m.origin = origin;
  m.lo_m = q.lo_m;
  m.step_m = q.step_m;
  std::tie(m.z_lo_m, m.z_hi_m) = heightRange(points, origin.z());
  m.xyz_base64 = std::move(q.base64_xyz);
  return m;
}

Json mapJson(const SceneCloud& cloud, const ScenePageMap& m) {
  return Json::object()
      .set("count", cloud.points_m.size())
      .set("total", cloud.total)
      .set("spacing_m", cloud.spacing_m)
      .set("lo", vecJson(m.lo_m))
      .set("step", vecJson(m.step_m))
      .set("z_range", Json::array({m.z_lo_m, m.z_hi_m}))
      .set("xyz", m.xyz_base64);
}

Json overlaysJson(const SceneHtml& s, const Vec3& origin) {
  Json lines = Json::array();
  for (const auto& l : s.polylines)
    lines.push(
        Json::object()
            .set("name", l.name)
            .set("rgb", Json::array({static_cast<double>(l.r), static_cast<double>(l.g), static_cast<double>(l.b)}))
            .set("xyz", float32Base64(l.points_m, origin)));
  Json zones = Json::array();
  for (const auto& z : s.zones) {
    Json xy = Json::array();
    for (const auto& v : z.polygon_m) xy.push(v.x() - origin.x()).push(v.y() - origin.y());
    zones.push(Json::object()
                   .set("name", z.name)
                   .set("xy", xy)
                   .set("z", Json::array({z.z_min_m - origin.z(), z.z_max_m - origin.z()})));
  }
  Json flights = Json::array();
  for (const auto& f : s.flights)
    flights.push(Json::object()
                     .set("name", f.name)
                     .set("value_label", f.value_label)
                     .set("t", float32Base64(f.t_s, 0.0))
                     .set("xyz", float32Base64(f.position_m, origin))
                     .set("value", float32Base64(f.value, 0.0)));
  Json stats = Json::array();
  for (const auto& st : s.stats) stats.push(Json::array().push(st.label).push(st.value));
  return Json::object()
      .set("lines", lines)
      .set("start", s.start_m ? vecJson(*s.start_m - origin) : Json())
      .set("goal", s.goal_m ? vecJson(*s.goal_m - origin) : Json())
      .set("zones", zones)
      .set("flights", flights)
      .set("stats", stats);
}

}  // namespace

std::vector<Vec3f> decimateScenePoints(const std::vector<Vec3f>& points, std::size_t max_points) {
  return scene_html::decimate(points, max_points).points_m;
}

void encodeScenePage(SceneCloud& cloud) {
  if (cloud.points_m.empty()) return;
  cloud.page =
      std::make_shared<const ScenePageMap>(pageMap(cloud.points_m, scene_html::boundsOf(cloud.points_m).center()));
}

SceneCloud decimateScene(const std::vector<Vec3f>& points, std::size_t max_points) {
  scene_html::DecimatedCloud d = scene_html::decimate(points, max_points);
  SceneCloud c;
  c.points_m = std::move(d.points_m);
  c.spacing_m = d.spacing_m;
  c.total = points.size();
  return c;
}

std::string sceneHtml(const SceneHtml& scene) {
  validate(scene);
  std::optional<SceneCloud> own;
  if (!scene.map_cloud) own = decimateScene(scene.map_points_m, scene.max_map_points);
  const SceneCloud& cloud = scene.map_cloud ? *scene.map_cloud : *own;
  // The map's encoding, made ahead with the same origin (the centre of its points) or here.
  std::optional<ScenePageMap> here;
  const Vec3 origin = cloud.page ? cloud.page->origin : displayOrigin(scene, cloud.points_m);
  if (!cloud.page) here = pageMap(cloud.points_m, origin);
  const ScenePageMap& page = cloud.page ? *cloud.page : *here;
  Json data = Json::object()
                  .set("title", scene.title)
                  .set("origin_local", vecJson(origin))
                  .set("map_offset", vecJson(scene.map_offset_m))
                  .set("map", mapJson(cloud, page))
                  .set("overlays", overlaysJson(scene, origin));
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // The script sets the document title from the data: no second escaping scheme for one string.
  html += "<title>torrt scene</title>\n<style>\n";
  html += scene_html::viewerStyle();
  html += "</style>\n</head>\n<body>\n<canvas id=\"view\"></canvas>\n";
  html +=
      "<div id=\"panel\"><h1 id=\"title\"></h1><div id=\"legend\"></div><table id=\"stats\"></table>"
      "<p id=\"help\">drag: orbit &middot; right-drag, shift-drag or two fingers: pan &middot; "
      "wheel or pinch: zoom &middot; R: reset &middot; T: top view &middot; H: hide this panel</p></div>\n";
  html +=
      "<div id=\"timebar\" hidden><button id=\"play\" type=\"button\">play</button>"
      "<input id=\"time\" type=\"range\" min=\"0\" max=\"1000\" value=\"1000\"><span id=\"time-label\"></span>"
      "</div>\n";
  html += "<pre id=\"render-status\">{\"status\":\"not run\"}</pre>\n";
  html += "<script type=\"application/json\" id=\"scene-data\">\n";
  html += scriptSafe(data.dump());
  html += "</script>\n";
  html += "<script>\n";
  html += scene_html::viewerScript();
  html += "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace torrt
