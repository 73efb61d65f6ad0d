// torrt_plan's mission files on AHN3 in absolute RD New coordinates (EPSG:28992): each file read
// as its format requires (nlohmann-json for JSON, the WPL columns, the KML coordinates), every
// position against PROJ's own command-line tool (cs2cs, from proj-bin), the legs' clearance by
// brute force over the map points, and the mission flags' errors.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include "torrt/core/types.hpp"
#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const torrt::Vec3 kAhn3Offset(84808.0, 447412.0, 0.0);  // the PLY header's offset_xyz
constexpr double kMetresPerDegree = 111320.0;           // to express lon/lat differences in metres

torrt::test::CommandResult plan(const std::string& args) {
  return torrt::test::runCommand(torrt::test::torrtPlanCommand(args));
}

std::vector<torrt::Vec3> readPathCsv(const std::string& file) {
  std::istringstream in(torrt::test::slurp(file));
  std::string line;
  std::getline(in, line);
  std::vector<torrt::Vec3> out;
  while (std::getline(in, line)) {
    torrt::Vec3 p;
    char c1, c2;
    std::istringstream l(line);
    l >> p.x() >> c1 >> p.y() >> c2 >> p.z();
    out.push_back(p);
  }
  return out;
}

struct LatLon {
  double lat, lon;
};

bool haveCs2cs() { return torrt::test::runCommand("command -v cs2cs").code == 0; }

// PROJ's own answer: cs2cs EPSG:28992 -> EPSG:4326 (latitude first, the CRS's axis order).
std::vector<LatLon> cs2csForward(const std::vector<torrt::Vec3>& pts, const std::string& dir) {
  {
    std::ofstream f(dir + "/rd.txt");
    f.precision(12);
    for (const auto& p : pts) f << p.x() << " " << p.y() << " 0\n";
  }
  const auto r = torrt::test::runCommand("cs2cs -f %.11f EPSG:28992 EPSG:4326 < '" + dir + "/rd.txt'");
  EXPECT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<LatLon> out;
  LatLon ll;
  double z;
  while (in >> ll.lat >> ll.lon >> z) out.push_back(ll);
  EXPECT_EQ(out.size(), pts.size()) << r.out;
  return out;
}

double metresApart(const LatLon& a, double lat, double lon) {
  const double dn = (a.lat - lat) * kMetresPerDegree;
  const double de = (a.lon - lon) * kMetresPerDegree * std::cos(a.lat * M_PI / 180.0);
  return std::hypot(dn, de);
}

// The documented home rule for a map without classes (docs/missions.md), by a scan: the
// 2nd-percentile (nearest rank) height of the points within the first of 16, 32, 64 m of p
// (horizontally) that holds at least 16.
double groundAround(const std::vector<torrt::Vec3f>& pts, const torrt::Vec3& p) {
  for (const double r : {16.0, 32.0, 64.0}) {
    std::vector<double> z;
    for (const auto& q : pts)
      if (std::hypot(q.x() - p.x(), q.y() - p.y()) <= r) z.push_back(q.z());
    if (z.size() < 16) continue;
    std::sort(z.begin(), z.end());
    return z[std::min(z.size() - 1, static_cast<std::size_t>(std::floor(0.02 * double(z.size()))))];
  }
  return -1e300;
}

// The documented home rule for a classified map, by a scan: the median (nearest rank) height of
// the ground-class points within the first of 1, 2, 4, 8, 16 m of p that holds at least 3.
double classifiedGroundAround(const std::vector<torrt::Vec3>& ground, const torrt::Vec3& p) {
  for (const double r : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    std::vector<double> z;
    for (const auto& q : ground)
      if (std::hypot(q.x() - p.x(), q.y() - p.y()) <= r) z.push_back(q.z());
    if (z.size() < 3) continue;
    std::sort(z.begin(), z.end());
    return z[std::min(z.size() - 1, static_cast<std::size_t>(std::floor(0.5 * double(z.size()))))];
  }
  return -1e300;
}

// A GeoJSON FeatureCollection of one Polygon given in RD New, converted to lon/lat by cs2cs.
std::string fenceGeoJson(const std::vector<torrt::Vec3>& rd_ring, const std::string& props, const std::string& dir) {
  const std::vector<LatLon> ll = cs2csForward(rd_ring, dir);
  std::ostringstream o;
  o.precision(12);
  o << "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", \"properties\": " << props
    << ", \"geometry\": {\"type\": \"Polygon\", \"coordinates\": [[";
  for (std::size_t i = 0; i <= ll.size(); ++i) {
    const LatLon& p = ll[i % ll.size()];
    o << (i ? ", " : "") << "[" << p.lon << ", " << p.lat << "]";
  }
  o << "]]}}]}\n";
  return o.str();
}

// The distance from p to a vertical prism (polygon x [lo, hi]) or, with inside = true, to its
// outside: the test's own geometry, independent of the library's.
double prismDistance(const std::vector<torrt::Vec3>& ring, double lo, double hi, const torrt::Vec3& p, bool outside) {
  bool in = false;
  double edge = 1e300;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const auto &a = ring[i], &b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()))
      in = !in;
    const double ex = b.x() - a.x(), ey = b.y() - a.y();
    const double t = std::clamp(((p.x() - a.x()) * ex + (p.y() - a.y()) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    edge = std::min(edge, std::hypot(a.x() + t * ex - p.x(), a.y() + t * ey - p.y()));
  }
  const bool in_band = p.z() >= lo && p.z() <= hi;
  if (outside) return (in && in_band) ? std::min({edge, p.z() - lo, hi - p.z()}) : 0.0;
  const double dh = in ? 0.0 : edge, dv = std::max({0.0, lo - p.z(), p.z() - hi});
  return std::hypot(dh, dv);
}

std::vector<torrt::Vec3> trajectoryPositions(const std::string& file) {
  std::istringstream in(torrt::test::slurp(file));
  std::string line;
  std::getline(in, line);
  std::vector<torrt::Vec3> out;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string t, x, y, z;
    std::getline(l, t, ',');
    std::getline(l, x, ',');
    std::getline(l, y, ',');
    std::getline(l, z, ',');
    out.emplace_back(std::stod(x), std::stod(y), std::stod(z));
  }
  return out;
}

// The smallest prism distance along the polyline (every 1 cm) less 5 mm: a lower bound.
double legsDistance(const std::vector<torrt::Vec3>& path, const std::vector<torrt::Vec3>& ring, double lo, double hi,
                    bool outside) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((path[i + 1] - path[i]).norm() / 0.01)));
    for (int k = 0; k <= n; ++k)
      best = std::min(best, prismDistance(ring, lo, hi, path[i] + (path[i + 1] - path[i]) * (double(k) / n), outside));
  }
  return best - 0.005;
}

class PlanMission : public ::testing::Test {
 protected:
  void SetUp() override {
    TORRT_REQUIRE_DATA_FILE("ahn3_delft_merged.ply");
    if (!haveCs2cs()) {
      if (torrt::test::dataRequired())
        GTEST_FAIL() << "cs2cs (Debian proj-bin) not installed and TORRT_REQUIRE_DATA is set";
      GTEST_SKIP() << "cs2cs (Debian proj-bin) not installed: no independent PROJ check";
    }
    map_file_ = torrt::test::dataFile("ahn3_delft_merged.ply");
    dir_ = torrt::test::tempDir("mission");
  }
  std::string ahn3(const std::string& extra) const {
    return "--map '" + map_file_ + "' --map-offset 84808,447412,0 --crs EPSG:28992 --quiet " + extra;
  }
  std::string map_file_, dir_;
};

}  // namespace

TEST_F(PlanMission, FourExportsMatchProjWithinOneCentimetre) {
  const std::string out = dir_ + "/o";
  const auto r =
      plan(ahn3("--position-uncertainty 0.5 --acceptance-radius 0.5 --start 84998.8,447503.3,16 "
                "--goal 84886.8,447636.3,16 --ceiling 20 --seed 2 --out '" +
                out + "'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<torrt::Vec3> path = readPathCsv(out + "/path.csv");
  ASSERT_GE(path.size(), 3u) << "the query is meant to need a detour";
  EXPECT_NEAR(path.front().x(), 84998.8, 1e-4);
  EXPECT_NEAR(path.back().y(), 447636.3, 1e-4);
  const std::vector<LatLon> proj = cs2csForward(path, dir_);
  ASSERT_EQ(proj.size(), path.size());

  // plan.json: the operation, its accuracy, the altitude frame and the margin.
  const json pj = json::parse(torrt::test::slurp(out + "/plan.json"));
  const json& m = pj.at("mission");
  EXPECT_EQ(m.at("crs"), "EPSG:28992");
  EXPECT_NE(m.at("transform").at("horizontal_operation").get<std::string>().find("Amersfoort to WGS 84"),
            std::string::npos);
  EXPECT_EQ(m.at("transform").at("horizontal_accuracy_m"), 1.0);
  EXPECT_EQ(m.at("transform").at("absolute_altitude"), false);
  EXPECT_EQ(m.at("altitude_frame"), "relative_to_home");
  const double required = m.at("clearance").at("required_clearance_m").get<double>();
  EXPECT_DOUBLE_EQ(required, 3.0 + 0.5 + 0.5 + 1.0);  // S + uncertainty + acceptance radius + accuracy

  // The legs keep S + margin from the map: brute force over every point, the airborne rule.
  const torrt::MapPtr map = torrt::test::realMap("ahn3_delft_merged.ply");
  ASSERT_TRUE(map);
  torrt::Path legs;
  for (const auto& p : path) legs.push_back(map->toLocal(p - kAhn3Offset));
  const double brute =
      torrt::test::bruteMinClearance(map->points(), torrt::MapKind::Airborne, legs, 0.05, required + 1);
  EXPECT_GE(brute, required - 1e-3);
  EXPECT_GE(m.at("clearance").at("legs_min_clearance_m").get<double>(), required);

  // Home: AHN3's PLY carries classes, so the ground class around the start, by a scan of the
  // class-2 points (read with the class filter the reader's own tests check).
  EXPECT_EQ(m.at("home").at("rule"), "classified");
  torrt::MapReadOptions ground_only;
  ground_only.keep_classes = {2};
  ground_only.classes_requested = true;
  const torrt::RawCloud ground = torrt::readPointCloudFile(map_file_, ground_only);
  const double home_z = classifiedGroundAround(ground.points, path.front() - kAhn3Offset);
  EXPECT_NEAR(m.at("home").at("map_m")[2].get<double>(), home_z, 1e-6);

  // mission.plan (QGroundControl): takeoff, a waypoint per later vertex, land.
  const json qgc = json::parse(torrt::test::slurp(out + "/mission.plan"));
  EXPECT_EQ(qgc.at("fileType"), "Plan");
  EXPECT_EQ(qgc.at("version"), 1);
  EXPECT_EQ(qgc.at("groundStation"), "QGroundControl");
  const json& mission = qgc.at("mission");
  EXPECT_EQ(mission.at("version"), 2);
  EXPECT_TRUE(mission.at("plannedHomePosition")[2].is_null()) << "no MSL altitude is known for RD New + NAP offline";
  EXPECT_LT(metresApart(proj.front(), mission.at("plannedHomePosition")[0], mission.at("plannedHomePosition")[1]),
            0.01);
  const json& items = mission.at("items");
  ASSERT_EQ(items.size(), path.size() + 1);
  EXPECT_EQ(items.front().at("command"), 22);
  EXPECT_EQ(items.back().at("command"), 21);
  const double speed =
      pj.at("smoothing").at("trajectory_length_m").get<double>() / pj.at("smoothing").at("duration_s").get<double>();
  EXPECT_NEAR(mission.at("cruiseSpeed").get<double>(), speed, 1e-3);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const json& it = items[i];
    EXPECT_EQ(it.at("command"), i == 0 ? 22 : 16);
    EXPECT_EQ(it.at("frame"), 3);
    const json& p = it.at("params");
    ASSERT_EQ(p.size(), 7u);
    EXPECT_LT(metresApart(proj[i], p[4], p[5]), 0.01) << "item " << i;
    EXPECT_NEAR(p[6].get<double>(), path[i].z() - home_z, 1e-3) << "item " << i;
    if (i > 0) {
      EXPECT_EQ(p[1], 0.5) << "acceptance radius";
    }
  }

  // mission.waypoints (QGC WPL 110): home, then the same items, 12 tab-separated columns.
  std::istringstream wpl(torrt::test::slurp(out + "/mission.waypoints"));
  std::string line;
  std::getline(wpl, line);
  EXPECT_EQ(line, "QGC WPL 110");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(wpl, line)) {
    std::vector<std::string> cols;
    std::istringstream l(line);
    std::string c;
    while (std::getline(l, c, '\t')) cols.push_back(c);
    ASSERT_EQ(cols.size(), 12u) << line;
    rows.push_back(cols);
  }
  ASSERT_EQ(rows.size(), path.size() + 2);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = rows[i + 1];
    EXPECT_EQ(c[0], std::to_string(i + 1));
    EXPECT_EQ(c[3], i == 0 ? "22" : "16");
    EXPECT_LT(metresApart(proj[i], std::stod(c[8]), std::stod(c[9])), 0.01) << "row " << i + 1;
    EXPECT_NEAR(std::stod(c[10]), path[i].z() - home_z, 1e-3);
  }

  // path.geojson (RFC 7946): [lon, lat], 2D since the heights do not convert; z relative to home.
  const json gj = json::parse(torrt::test::slurp(out + "/path.geojson"));
  EXPECT_EQ(gj.at("type"), "FeatureCollection");
  const json& line_f = gj.at("features").at(0);
  EXPECT_EQ(line_f.at("geometry").at("type"), "LineString");
  EXPECT_NE(line_f.at("properties").at("altitude_reference").get<std::string>().find("relative to home"),
            std::string::npos);
  const json& coords = line_f.at("geometry").at("coordinates");
  ASSERT_EQ(coords.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_EQ(coords[i].size(), 2u);
    EXPECT_LT(metresApart(proj[i], coords[i][1], coords[i][0]), 0.01) << "vertex " << i;
    EXPECT_NEAR(line_f.at("properties").at("alt_rel_home_m")[i].get<double>(), path[i].z() - home_z, 1e-3);
  }

  // path.kml: one LineString "lon,lat,alt ..." relativeToGround, heights above the scanned ground.
  const std::string kml = torrt::test::slurp(out + "/path.kml");
  EXPECT_EQ(kml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">", 0),
            0u);
  const auto a = kml.find("<coordinates>"), b = kml.find("</coordinates>");
  ASSERT_NE(a, std::string::npos);
  EXPECT_NE(kml.substr(0, a).find("<altitudeMode>relativeToGround</altitudeMode>"), std::string::npos);
  std::istringstream kc(kml.substr(a + 13, b - a - 13));
  std::string tuple;
  std::size_t i = 0;
  while (kc >> tuple) {
    double lon, lat, alt;
    char c1, c2;
    std::istringstream t(tuple);
    t >> lon >> c1 >> lat >> c2 >> alt;
    ASSERT_LT(i, path.size());
    EXPECT_LT(metresApart(proj[i], lat, lon), 0.01) << "kml vertex " << i;
    // relativeToGround: above the scanned ground below the vertex, by the documented rule.
    EXPECT_NEAR(alt, path[i].z() - (groundAround(map->points(), legs[i]) + map->offset().z()), 1e-3);
    ++i;
  }
  EXPECT_EQ(i, path.size());
}

TEST_F(PlanMission, LonLatStartAndGoalLandOnTheirRdNewPoints) {
  // The start and goal of the test above, converted by cs2cs, given back as lon,lat,alt.
  const std::vector<LatLon> ll = cs2csForward({{84998.8, 447503.3, 0}, {84886.8, 447636.3, 0}}, dir_);
  ASSERT_EQ(ll.size(), 2u);
  char s[96], g[96];
  std::snprintf(s, sizeof s, "%.11f,%.11f,16", ll[0].lon, ll[0].lat);
  std::snprintf(g, sizeof g, "%.11f,%.11f,16", ll[1].lon, ll[1].lat);
  const std::string out = dir_ + "/ll";
  const auto r =
      plan(ahn3(std::string("--coords lonlat --start ") + s + " --goal " + g +
                " --ceiling 20 --position-uncertainty 0.5 --acceptance-radius 0.5 --mission-end rtl --seed 2 --out '" +
                out + "'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<torrt::Vec3> path = readPathCsv(out + "/path.csv");
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT((path.front() - torrt::Vec3(84998.8, 447503.3, 16)).norm(), 0.01);
  EXPECT_LT((path.back() - torrt::Vec3(84886.8, 447636.3, 16)).norm(), 0.01);
  const json qgc = json::parse(torrt::test::slurp(out + "/mission.plan"));
  EXPECT_EQ(qgc.at("mission").at("items").back().at("command"), 20) << "--mission-end rtl";
  const json pj = json::parse(torrt::test::slurp(out + "/plan.json"));
  EXPECT_EQ(pj.at("mission").at("given").at("start")[0].get<double>(), std::stod(s));
}

TEST(PlanMissionFlags, ErrorsNameTheFlagAndNoMissionWithoutCrs) {
  const std::string dir = torrt::test::tempDir("mission-flags");
  {
    std::ofstream f(dir + "/ground.xyz");
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j <= 80; ++j) f << i * 0.5 << " " << j * 0.5 << " 0\n";
  }
  const std::string base = "--map '" + dir + "/ground.xyz' --start 5,5,6 --goal 35,35,6 --ceiling 12 --safe-dist 2 ";
  const auto ok = plan(base + "--quiet --out '" + dir + "/plain'");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir + "/plain/path.csv"));
  for (const char* f : {"mission.plan", "mission.waypoints", "path.geojson", "path.kml"})
    EXPECT_FALSE(fs::exists(dir + "/plain/" + f)) << f << " without a CRS";
  EXPECT_EQ(torrt::test::slurp(dir + "/plain/plan.json").find("\"mission\""), std::string::npos);

  // The same ground placed in RD New: the default margin is S + GNSS 2.5 m + acceptance 1 m + the
  // operation's stated 1 m, and the planner keeps it.
  const auto geo = plan("--map '" + dir +
                        "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                        "--start 85005,447005,10 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --quiet --out '" +
                        dir + "/geo'");
  ASSERT_EQ(geo.code, 0) << geo.err;
  const json gp = json::parse(torrt::test::slurp(dir + "/geo/plan.json"));
  EXPECT_DOUBLE_EQ(gp.at("mission").at("clearance").at("required_clearance_m").get<double>(), 2.0 + 2.5 + 1.0 + 1.0);
  EXPECT_GE(gp.at("result").at("min_clearance_m").get<double>(), 6.5);
  EXPECT_EQ(gp.at("mission").at("home").at("map_m")[2], 0.0);
  // Where the datum converts (UTM 31N + EGM96 heights, whose grid proj-data ships) and
  // --altitude-frame msl asks: MAV frame 0 with the EGM96 heights, home's altitude known, GeoJSON
  // with ellipsoid heights (against cs2cs) and KML absolute.
  if (haveCs2cs()) {
    const auto msl = plan("--map '" + dir +
                          "/ground.xyz' --map-offset 500000,5760000,40 --crs EPSG:32631+5773 "
                          "--altitude-frame msl --start 500005,5760005,50 --goal 500035,5760035,50 --ceiling 60 "
                          "--safe-dist 2 --position-uncertainty 0.5 --quiet --out '" +
                          dir + "/msl'");
    ASSERT_EQ(msl.code, 0) << msl.err;
    const json mp = json::parse(torrt::test::slurp(dir + "/msl/mission.plan"));
    EXPECT_EQ(mp.at("mission").at("plannedHomePosition")[2], 40.0);
    EXPECT_EQ(mp.at("mission").at("globalPlanAltitudeMode"), 2);
    const json& first = mp.at("mission").at("items").at(0);
    EXPECT_EQ(first.at("frame"), 0);
    EXPECT_EQ(first.at("params")[6], 50.0);
    EXPECT_EQ(json::parse(torrt::test::slurp(dir + "/msl/plan.json")).at("mission").at("altitude_frame"), "msl");
    // Relative altitudes over the same datum: home's mean-sea-level height is still known, and
    // both files give it where QGroundControl reads home (plannedHomePosition; WPL row 0, frame 0).
    const auto rel = plan("--map '" + dir +
                          "/ground.xyz' --map-offset 500000,5760000,40 --crs EPSG:32631+5773 "
                          "--start 500005,5760005,50 --goal 500035,5760035,50 --ceiling 60 --safe-dist 2 "
                          "--position-uncertainty 0.5 --quiet --out '" +
                          dir + "/rel'");
    ASSERT_EQ(rel.code, 0) << rel.err;
    const json rp = json::parse(torrt::test::slurp(dir + "/rel/mission.plan"));
    EXPECT_EQ(rp.at("mission").at("plannedHomePosition")[2], 40.0);
    EXPECT_EQ(rp.at("mission").at("items").at(0).at("frame"), 3);
    std::istringstream wpl(torrt::test::slurp(dir + "/rel/mission.waypoints"));
    std::string header, row0;
    std::getline(wpl, header);
    std::getline(wpl, row0);
    std::vector<std::string> cols;
    std::istringstream rc(row0);
    for (std::string c; std::getline(rc, c, '\t');) cols.push_back(c);
    ASSERT_EQ(cols.size(), 12u) << row0;
    EXPECT_EQ(cols[1], "1");  // the current (home) row
    EXPECT_EQ(cols[2], "0");  // MAV_FRAME_GLOBAL: above mean sea level
    EXPECT_DOUBLE_EQ(std::stod(cols[10]), 40.0);
    std::ofstream(dir + "/utm.txt") << "500005 5760005 50\n";
    const auto ell = torrt::test::runCommand("cs2cs -f %.11f EPSG:32631+5773 EPSG:4979 < '" + dir + "/utm.txt'");
    ASSERT_EQ(ell.code, 0) << ell.err;
    double lat = 0, lon = 0, h = 0;
    std::istringstream(ell.out) >> lat >> lon >> h;
    const json gj = json::parse(torrt::test::slurp(dir + "/msl/path.geojson"));
    const json& p0 = gj.at("features").at(0).at("geometry").at("coordinates").at(0);
    ASSERT_EQ(p0.size(), 3u);
    EXPECT_NEAR(p0[2].get<double>(), h, 0.01) << "ellipsoid height";
    EXPECT_LT(metresApart(LatLon{lat, lon}, p0[1], p0[0]), 0.01);
    EXPECT_NE(torrt::test::slurp(dir + "/msl/path.kml").find("<altitudeMode>absolute</altitudeMode>"),
              std::string::npos);
  }

  // Same inputs, same bytes, in every mission file.
  const auto again = plan("--map '" + dir +
                          "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                          "--start 85005,447005,10 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --quiet --out '" +
                          dir + "/geo2'");
  ASSERT_EQ(again.code, 0) << again.err;
  for (const char* f : {"mission.plan", "mission.waypoints", "path.geojson", "path.kml", "path.csv"})
    EXPECT_EQ(torrt::test::slurp(dir + "/geo/" + f), torrt::test::slurp(dir + "/geo2/" + f)) << f;
  const auto near = plan("--map '" + dir +
                         "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                         "--start 85005,447005,5 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --out '" +
                         dir + "/never'");
  EXPECT_EQ(near.code, 2) << "5 m above the ground is within S + margin = 6.5 m";
  EXPECT_NE(near.err.find("--start"), std::string::npos) << near.err;

  // Geofence files: missing, and malformed, are file errors naming the file and the field.
  const std::string geo_base = "--map '" + dir +
                               "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                               "--start 85005,447005,10 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --out '" +
                               dir + "/never' ";
  const auto missing = plan(geo_base + "--geofence '" + dir + "/nofile.geojson'");
  EXPECT_EQ(missing.code, 3) << missing.err;
  EXPECT_NE(missing.err.find("nofile.geojson"), std::string::npos) << missing.err;
  std::ofstream(dir + "/bad.geojson") << R"({"type": "Feature", "properties": {"type": "keepout"},
    "geometry": {"type": "Polygon", "coordinates": [[[4.3, 52.0], [4.31, 52.0], [4.31, 52.01], [4.3, 52.0]]]}})";
  const auto bad = plan(geo_base + "--geofence '" + dir + "/bad.geojson'");
  EXPECT_EQ(bad.code, 3) << bad.err;
  EXPECT_NE(bad.err.find("bad.geojson: feature 0: field 'properties.type'"), std::string::npos) << bad.err;
  const auto no_crs = plan(base + "--geofence '" + dir + "/bad.geojson' --out '" + dir + "/never'");
  EXPECT_EQ(no_crs.code, 2);
  EXPECT_NE(no_crs.err.find("--geofence: the map's CRS is unknown"), std::string::npos) << no_crs.err;

  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"--crs EPSG:999999", "--crs: CRS 'EPSG:999999'"},
      {"--crs EPSG:4326", "not projected"},
      {"--coords lonlat", "--coords lonlat: the map's CRS is unknown"},
      {"--coords utm", "--coords: 'utm'"},
      {"--crs EPSG:28992 --position-uncertainty -1", "--position-uncertainty"},
      {"--crs EPSG:28992 --acceptance-radius 0", "--acceptance-radius"},
      {"--crs EPSG:28992 --mission-end hover", "--mission-end: 'hover'"},
      {"--crs EPSG:28992 --altitude-frame wgs84", "--altitude-frame: 'wgs84'"},
      {"--crs EPSG:28992 --autopilot dji", "--autopilot: 'dji'"},
      {"--map-offset 1,2", "--map-offset"},
  };
  for (const auto& c : cases) {
    const auto r = plan(base + c.args + " --out '" + dir + "/never'");
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/never"));
}

TEST_F(PlanMission, KeepOutWallAcrossTheStraightLineIsKeptAtSPlusMargin) {
  // Start and goal see each other (a straight 2-vertex path without the zone); a 60 m wall of
  // a zone, 10 m thick, stands across the line, from the ground to 100 m.
  const torrt::Vec3 start(84828, 447442, 28), goal(85048, 447612, 28);
  const torrt::Vec3 mid = 0.5 * (start + goal), d = (goal - start).normalized(), n(-d.y(), d.x(), 0);
  std::vector<torrt::Vec3> wall;
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{-5, -30}, {5, -30}, {5, 30}, {-5, 30}})
    wall.push_back(mid + a * d + b * n);
  std::ofstream(dir_ + "/wall.geojson") << fenceGeoJson(
      wall, "{\"name\": \"wall\", \"min_alt_m\": 0, \"max_alt_m\": 100}", dir_);
  const std::string ends = "--start 84828,447442,28 --goal 85048,447612,28 --seed 1 ";
  const auto open = plan(ahn3(ends + "--out '" + dir_ + "/open'"));
  ASSERT_EQ(open.code, 0) << open.err;
  ASSERT_EQ(readPathCsv(dir_ + "/open/path.csv").size(), 2u) << "without the zone the line is free";
  EXPECT_LT(legsDistance(readPathCsv(dir_ + "/open/path.csv"), wall, 0, 100, false), 0.0) << "it crosses the wall";

  const auto r = plan(ahn3(ends + "--geofence '" + dir_ + "/wall.geojson' --out '" + dir_ + "/fenced'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const json pj = json::parse(torrt::test::slurp(dir_ + "/fenced/plan.json"));
  const double required = pj.at("mission").at("clearance").at("required_clearance_m").get<double>();
  EXPECT_DOUBLE_EQ(required, 7.5);
  const std::vector<torrt::Vec3> path = readPathCsv(dir_ + "/fenced/path.csv");
  ASSERT_GE(path.size(), 3u);
  EXPECT_GE(legsDistance(path, wall, 0, 100, false), required - 1e-3) << "legs, brute force";
  double traj = 1e300;
  for (const auto& p : trajectoryPositions(dir_ + "/fenced/trajectory.csv"))
    traj = std::min(traj, prismDistance(wall, 0, 100, p, false));
  EXPECT_GE(traj, required - 1e-3) << "trajectory samples, brute force";
  const json& fence = pj.at("mission").at("geofence");
  EXPECT_EQ(fence.at("zones").at(0).at("name"), "wall");
  EXPECT_GE(fence.at("legs_min_clearance_m").get<double>(), required);
  EXPECT_LE(fence.at("legs_min_clearance_m").get<double>(), legsDistance(path, wall, 0, 100, false) + 0.02);

  // The fence travels with the mission: QGC [lat, lon] within 1 cm of the wall's corners.
  const json qgc = json::parse(torrt::test::slurp(dir_ + "/fenced/mission.plan"));
  const json& poly = qgc.at("geoFence").at("polygons").at(0);
  EXPECT_EQ(poly.at("inclusion"), false);
  const std::vector<LatLon> corners = cs2csForward(wall, dir_);
  ASSERT_EQ(poly.at("polygon").size(), corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i)
    EXPECT_LT(metresApart(corners[i], poly.at("polygon")[i][0], poly.at("polygon")[i][1]), 0.01);
  const json gj = json::parse(torrt::test::slurp(dir_ + "/fenced/path.geojson"));
  EXPECT_EQ(gj.at("features").back().at("properties").at("role"), "zone");

  // A start inside the zone, or too close to it, is a usage error naming the zone.
  const std::string m =
      "--start " + std::to_string(mid.x()) + "," + std::to_string(mid.y()) + ",28 --goal 85048,447612,28 ";
  const auto inside = plan(ahn3(m + "--geofence '" + dir_ + "/wall.geojson' --out '" + dir_ + "/never'"));
  EXPECT_EQ(inside.code, 2);
  EXPECT_NE(inside.err.find("--start"), std::string::npos) << inside.err;
  EXPECT_NE(inside.err.find("inside exclusion zone 0 'wall'"), std::string::npos) << inside.err;
  const torrt::Vec3 near = mid - (5 + 3) * d;  // 3 m from the wall's face, inside S + margin
  const auto close =
      plan(ahn3("--start " + std::to_string(near.x()) + "," + std::to_string(near.y()) +
                ",28 --goal 85048,447612,28 --geofence '" + dir_ + "/wall.geojson' --out '" + dir_ + "/never'"));
  EXPECT_EQ(close.code, 2);
  EXPECT_NE(close.err.find("m from exclusion zone 0 'wall'"), std::string::npos) << close.err;
  EXPECT_FALSE(fs::exists(dir_ + "/never"));
}

TEST_F(PlanMission, KeepInZoneHoldsThePathInside) {
  // A keep-in corridor around the straight line, 30 m wide, below 32 m: the path must stay
  // S + margin inside its walls and under its top.
  const torrt::Vec3 start(84828, 447442, 24), goal(85048, 447612, 24);
  const torrt::Vec3 d = (goal - start).normalized(), n(-d.y(), d.x(), 0);
  const std::vector<torrt::Vec3> corridor = {start - 15 * d - 15 * n, goal + 15 * d - 15 * n, goal + 15 * d + 15 * n,
                                             start - 15 * d + 15 * n};
  std::ofstream(dir_ + "/corridor.geojson")
      << fenceGeoJson(corridor, "{\"type\": \"inclusion\", \"name\": \"corridor\", \"max_alt_m\": 32}", dir_);
  const std::string fence = "--geofence '" + dir_ + "/corridor.geojson' --position-uncertainty 0.5 ";
  const auto r = plan(ahn3(fence + "--start 84828,447442,24 --goal 85048,447612,24 --out '" + dir_ + "/in'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const json pj = json::parse(torrt::test::slurp(dir_ + "/in/plan.json"));
  const double required = pj.at("mission").at("clearance").at("required_clearance_m").get<double>();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_GE(legsDistance(readPathCsv(dir_ + "/in/path.csv"), corridor, -inf, 32, true), required - 1e-3);
  double traj = 1e300;
  for (const auto& p : trajectoryPositions(dir_ + "/in/trajectory.csv"))
    traj = std::min(traj, prismDistance(corridor, -inf, 32, p, true));
  EXPECT_GE(traj, required - 1e-3);
  EXPECT_EQ(json::parse(torrt::test::slurp(dir_ + "/in/mission.plan")).at("geoFence").at("polygons")[0].at("inclusion"),
            true);
  // A goal outside the corridor.
  const auto out = plan(ahn3(fence + "--start 84828,447442,24 --goal 85048,447700,24 --out '" + dir_ + "/never'"));
  EXPECT_EQ(out.code, 2);
  EXPECT_NE(out.err.find("--goal"), std::string::npos) << out.err;
  EXPECT_NE(out.err.find("outside every inclusion zone"), std::string::npos) << out.err;
}

TEST_F(PlanMission, WaypointMissionPassesEveryWaypointInOrder) {
  const torrt::Vec3 start(84828, 447442, 28), goal(85048, 447612, 28);
  const std::vector<torrt::Vec3> wps = {{84900, 447600, 26}, {85000, 447450, 26}, {84950, 447520, 27}};
  std::ofstream(dir_ + "/wps.csv") << "x_m,y_m,z_m\n84900,447600,26\n# a comment\n85000,447450,26\n84950,447520,27\n";
  const std::string ends = "--start 84828,447442,28 --goal 85048,447612,28 --waypoints '" + dir_ + "/wps.csv' ";

  // Given order: path.csv holds start, the waypoints in file order, the goal (each as a vertex).
  const auto r = plan(ahn3(ends + "--out '" + dir_ + "/given'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<torrt::Vec3> path = readPathCsv(dir_ + "/given/path.csv");
  std::vector<torrt::Vec3> stops = {start, wps[0], wps[1], wps[2], goal};
  std::size_t at = 0;
  for (const auto& s : stops) {
    while (at < path.size() && (path[at] - s).norm() > 1e-4) ++at;
    EXPECT_LT(at, path.size()) << "stop " << s.transpose() << " missing or out of order";
  }
  // The trajectory passes through every stop (within 1 cm of a 100 Hz chord), in time order.
  const std::vector<torrt::Vec3> traj = trajectoryPositions(dir_ + "/given/trajectory.csv");
  std::size_t k = 0;
  for (const auto& s : stops) {
    double best = 1e300;
    std::size_t best_k = k;
    for (std::size_t i = k; i + 1 < traj.size(); ++i) {
      const torrt::Vec3 ab = traj[i + 1] - traj[i];
      const double t = ab.squaredNorm() > 0 ? std::clamp((s - traj[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      const double dist = (traj[i] + t * ab - s).norm();
      if (dist < best) {
        best = dist;
        best_k = i;
      }
    }
    EXPECT_LT(best, 0.01) << "trajectory misses stop " << s.transpose();
    k = best_k;
  }
  const json pj = json::parse(torrt::test::slurp(dir_ + "/given/plan.json"));
  EXPECT_EQ(pj.at("route").at("legs").size(), 4u);
  EXPECT_EQ(pj.at("route").at("waypoint_order"), json::array({1, 2, 3}));
  EXPECT_EQ(pj.at("smoothing_status"), "ok");
  const json qgc = json::parse(torrt::test::slurp(dir_ + "/given/mission.plan"));
  EXPECT_EQ(qgc.at("mission").at("items").size(), path.size() + 1);

  // --order shortest: the legs here are straight (open air), so the shortest order is the best
  // of the 6 permutations by straight-line lengths, computed here.
  const auto s = plan(ahn3(ends + "--order shortest --out '" + dir_ + "/shortest'"));
  ASSERT_EQ(s.code, 0) << s.err;
  std::vector<std::size_t> perm = {0, 1, 2}, best;
  double best_len = 1e300;
  do {
    double len = (wps[perm[0]] - start).norm() + (goal - wps[perm[2]]).norm();
    for (int i = 0; i < 2; ++i) len += (wps[perm[i + 1]] - wps[perm[i]]).norm();
    if (len < best_len) {
      best_len = len;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  const std::vector<torrt::Vec3> sp = readPathCsv(dir_ + "/shortest/path.csv");
  ASSERT_EQ(sp.size(), 5u) << "straight legs";
  for (int i = 0; i < 3; ++i) EXPECT_LT((sp[i + 1] - wps[best[i]]).norm(), 1e-4) << i;
  EXPECT_NEAR(torrt::pathLength(sp), best_len, 1e-3);

  // --stop-at-waypoints: the trajectory comes to rest at every waypoint (the row nearest to each).
  const auto st = plan(ahn3(ends + "--stop-at-waypoints --out '" + dir_ + "/stops'"));
  ASSERT_EQ(st.code, 0) << st.err;
  {
    std::istringstream in(torrt::test::slurp(dir_ + "/stops/trajectory.csv"));
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream l(line);
      std::vector<double> v(7);
      for (double& x : v) l >> x;
      rows.push_back(v);
    }
    for (const auto& w : wps) {
      const auto it = std::min_element(rows.begin(), rows.end(), [&](const auto& p, const auto& q) {
        return (torrt::Vec3(p[1], p[2], p[3]) - w).norm() < (torrt::Vec3(q[1], q[2], q[3]) - w).norm();
      });
      EXPECT_LT((torrt::Vec3((*it)[1], (*it)[2], (*it)[3]) - w).norm(), 0.01) << w.transpose();
      EXPECT_LT(torrt::Vec3((*it)[4], (*it)[5], (*it)[6]).norm(), 0.01) << "at rest at " << w.transpose();
    }
  }

  // --return-home closes the loop and lands at the start.
  const auto h = plan(ahn3(ends + "--return-home --out '" + dir_ + "/home'"));
  ASSERT_EQ(h.code, 0) << h.err;
  const std::vector<torrt::Vec3> hp = readPathCsv(dir_ + "/home/path.csv");
  EXPECT_LT((hp.back() - start).norm(), 1e-4);
  EXPECT_LT((hp[hp.size() - 2] - goal).norm(), 1e-4);
  const json hq = json::parse(torrt::test::slurp(dir_ + "/home/mission.plan"));
  const json& land = hq.at("mission").at("items").back();
  EXPECT_EQ(land.at("command"), 21);
  const std::vector<LatLon> home_ll = cs2csForward({start}, dir_);
  EXPECT_LT(metresApart(home_ll[0], land.at("params")[4], land.at("params")[5]), 0.01);

  // A waypoint in a building, and a malformed row, name the file, the waypoint or line.
  std::ofstream(dir_ + "/bad_wp.csv") << "84900,447600,26\n84950,447520,1\n";
  const auto in = plan(ahn3("--start 84828,447442,28 --goal 85048,447612,28 --waypoints '" + dir_ +
                            "/bad_wp.csv' --out '" + dir_ + "/never'"));
  EXPECT_EQ(in.code, 2) << in.err;
  EXPECT_NE(in.err.find("bad_wp.csv: waypoint 2"), std::string::npos) << in.err;
  std::ofstream(dir_ + "/bad_row.csv") << "84900,447600,26\n84950;447520\n";
  const auto row = plan(ahn3("--start 84828,447442,28 --goal 85048,447612,28 --waypoints '" + dir_ +
                             "/bad_row.csv' --out '" + dir_ + "/never'"));
  EXPECT_EQ(row.code, 3) << row.err;
  EXPECT_NE(row.err.find("bad_row.csv: line 2"), std::string::npos) << row.err;
  EXPECT_FALSE(fs::exists(dir_ + "/never"));
}

TEST(PlanMissionRoute, MapFrameWaypointsWithoutCrsAndTheOrderHeuristicAboveEight) {
  // Open ground (no CRS: no mission files, the route alone): 10 waypoints at 6 m, so every leg is
  // straight and a mission's length is the sum of straight lines.
  const std::string dir = torrt::test::tempDir("mission-route");
  {
    std::ofstream f(dir + "/ground.xyz");
    for (int i = 0; i <= 120; ++i)
      for (int j = 0; j <= 120; ++j) f << i * 0.5 << " " << j * 0.5 << " 0\n";
  }
  const std::vector<torrt::Vec3> wps = {{50, 10, 6}, {10, 50, 6}, {30, 30, 6}, {55, 55, 6}, {5, 20, 6},
                                        {40, 5, 6},  {20, 40, 6}, {45, 35, 6}, {15, 10, 6}, {35, 50, 6}};
  {
    std::ofstream f(dir + "/wps.csv");
    for (const auto& w : wps) f << w.x() << "," << w.y() << "," << w.z() << "\n";
  }
  const torrt::Vec3 start(3, 3, 6), goal(57, 3, 6);
  const std::string base = "--map '" + dir +
                           "/ground.xyz' --start 3,3,6 --goal 57,3,6 --ceiling 12 --safe-dist 2 "
                           "--quiet --waypoints '" +
                           dir + "/wps.csv' ";
  const auto r = plan(base + "--order shortest --out '" + dir + "/o'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/o/mission.plan")) << "no CRS, no mission files";
  const json pj = json::parse(torrt::test::slurp(dir + "/o/plan.json"));
  const json& route = pj.at("route");
  EXPECT_NE(route.at("order_rule").get<std::string>().find("heuristic"), std::string::npos);
  std::vector<std::size_t> order;
  for (const auto& k : route.at("waypoint_order")) order.push_back(k.get<std::size_t>() - 1);
  ASSERT_EQ(order.size(), wps.size());
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i) << "every waypoint once";
  // path.csv visits them in that order.
  const std::vector<torrt::Vec3> path = readPathCsv(dir + "/o/path.csv");
  std::size_t at = 0;
  for (const std::size_t k : order) {
    while (at < path.size() && (path[at] - wps[k]).norm() > 1e-4) ++at;
    EXPECT_LT(at, path.size()) << "waypoint " << k + 1;
  }
  // Its length against the file's order and against the optimum over all 10! orders.
  const auto tour = [&](const std::vector<std::size_t>& o) {
    double len = (wps[o.front()] - start).norm() + (goal - wps[o.back()]).norm();
    for (std::size_t i = 0; i + 1 < o.size(); ++i) len += (wps[o[i + 1]] - wps[o[i]]).norm();
    return len;
  };
  std::vector<std::size_t> perm(wps.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  const double given = tour(perm);
  double best = 1e300;
  do best = std::min(best, tour(perm));
  while (std::next_permutation(perm.begin(), perm.end()));
  const double found = torrt::pathLength(path);
  EXPECT_NEAR(found, tour(order), 1e-3);
  EXPECT_LE(found, given + 1e-6);
  EXPECT_GE(found, best - 1e-6);
  std::cout << "order heuristic: " << found << " m, optimum " << best << " m (" << found / best << "x), file order "
            << given << " m\n";

  // Flag errors.
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--order fastest", "--order: 'fastest'"},
           {"--order shortest --waypoints ''", "--waypoints: empty file name"},
           {"--return-home --wind-envelope 3", "--wind-envelope: not with --waypoints or --return-home"},
           {"--return-home --optimize-time 1", "--optimize-time: not with --waypoints or --return-home"},
       }) {
    const auto e =
        plan("--map '" + dir + "/ground.xyz' --start 3,3,6 --goal 57,3,6 " + args + " --out '" + dir + "/never'");
    EXPECT_EQ(e.code, 2) << args;
    EXPECT_NE(e.err.find(says), std::string::npos) << args << "\n" << e.err;
  }
  const auto e1 =
      plan("--map '" + dir + "/ground.xyz' --start 3,3,6 --goal 57,3,6 --order shortest --out '" + dir + "/never'");
  EXPECT_EQ(e1.code, 2);
  EXPECT_NE(e1.err.find("--order shortest: needs --waypoints"), std::string::npos) << e1.err;
  const auto e2 =
      plan("--map '" + dir + "/ground.xyz' --start 3,3,6 --goal 57,3,6 --stop-at-waypoints --out '" + dir + "/never'");
  EXPECT_EQ(e2.code, 2);
  EXPECT_NE(e2.err.find("--stop-at-waypoints: needs"), std::string::npos) << e2.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
}

// Home is where the crew takes off, on the ground: a start above a tree canopy (8-10 m over a
// flat ground at 0 m) has home on the ground, not on the canopy, so the mission's relative
// altitudes are the path's heights above the ground. The legs a vehicle flies from the ground
// with those altitudes keep the required clearance from every point of the file (brute force).
// --home names another take-off point, even one outside the scan.
TEST(PlanMissionHome, HomeIsTheGroundUnderATreeOrTheGivenPoint) {
  const std::string dir = torrt::test::tempDir("mission-home");
  std::vector<torrt::Vec3f> pts;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) pts.emplace_back(float(i * 0.5), float(j * 0.5), 0.0f);
  for (double z = 8; z <= 10; z += 1)  // the canopy: a 3 m disk of points at 8, 9 and 10 m
    for (double x = -3; x <= 3; x += 0.5)
      for (double y = -3; y <= 3; y += 0.5)
        if (x * x + y * y <= 9) pts.emplace_back(float(10 + x), float(10 + y), float(z));
  {
    std::ofstream f(dir + "/tree.xyz");
    for (const torrt::Vec3f& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  const std::string base = "--map '" + dir +
                           "/tree.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 --map-kind full3d "
                           "--start 85010,447010,14 --goal 85035,447035,14 --ceiling 20 --safe-dist 1 "
                           "--position-uncertainty 1 --acceptance-radius 0.5 --quiet ";
  const auto flownFromGround = [&](const std::string& out, double takeoff_z) {
    // The waypoints the autopilot flies: lon/lat are the path's own (checked elsewhere against
    // PROJ), the height is the take-off height plus the altitude relative to home.
    const json mp = json::parse(torrt::test::slurp(out + "/mission.plan"));
    const std::vector<torrt::Vec3> path = readPathCsv(out + "/path.csv");
    std::vector<double> alts;
    for (const json& it : mp.at("mission").at("items"))
      if (it.at("command") == 22 || it.at("command") == 16) alts.push_back(it.at("params")[6].get<double>());
    EXPECT_EQ(alts.size(), path.size());
    torrt::Path flown;
    for (std::size_t i = 0; i < std::min(alts.size(), path.size()); ++i) {
      EXPECT_NEAR(alts[i], path[i].z() - takeoff_z, 1e-3) << "waypoint " << i;
      flown.push_back(torrt::Vec3(path[i].x() - 85000, path[i].y() - 447000, takeoff_z + alts[i]));
    }
    return flown;
  };

  const auto tree = plan(base + "--out '" + dir + "/tree'");
  ASSERT_EQ(tree.code, 0) << tree.err;
  EXPECT_NE(tree.err.find("home 85010,447010,0 (estimated"), std::string::npos) << tree.err;
  EXPECT_NE(tree.err.find("the start is 14.00 m above it"), std::string::npos) << tree.err;
  const json tp = json::parse(torrt::test::slurp(dir + "/tree/plan.json"));
  const json& home = tp.at("mission").at("home");
  EXPECT_EQ(home.at("rule"), "estimated");
  EXPECT_EQ(home.at("map_m")[2], 0.0);
  EXPECT_DOUBLE_EQ(home.at("start_above_home_m").get<double>(), 14.0);
  const double required = tp.at("mission").at("clearance").at("required_clearance_m").get<double>();
  const torrt::Path flown = flownFromGround(dir + "/tree", 0.0);
  EXPECT_GE(torrt::test::bruteMinClearance(pts, torrt::MapKind::Full3d, flown, 0.01, 10.0), required - 0.01);

  // path.kml: RD New heights do not convert to mean sea level offline, so relativeToGround holds
  // the heights above the scanned ground below each vertex (0 m everywhere here): path.csv's z.
  const auto kmlHeights = [&](const std::string& out) {
    const std::string kml = torrt::test::slurp(out + "/path.kml");
    EXPECT_NE(kml.find("heights above the scanned ground below each vertex"), std::string::npos);
    const std::size_t a = kml.find("<coordinates>"), b = kml.find("</coordinates>");
    std::istringstream in(kml.substr(a + 13, b - a - 13));
    std::vector<double> h;
    std::string t;
    while (in >> t) h.push_back(std::stod(t.substr(t.rfind(',') + 1)));
    return h;
  };
  {
    const std::vector<torrt::Vec3> path = readPathCsv(dir + "/tree/path.csv");
    const std::vector<double> h = kmlHeights(dir + "/tree");
    ASSERT_EQ(h.size(), path.size());
    for (std::size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i], path[i].z(), 1e-3) << "vertex " << i;
  }

  // A take-off point the crew chose outside the scan, 1 m below the ground.
  const auto given = plan(base + "--home 84990,446990,-1 --out '" + dir + "/given'");
  ASSERT_EQ(given.code, 0) << given.err;
  {
    const std::vector<torrt::Vec3> path = readPathCsv(dir + "/given/path.csv");
    const std::vector<double> h = kmlHeights(dir + "/given");  // still above the ground, not above home
    ASSERT_EQ(h.size(), path.size());
    for (std::size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i], path[i].z(), 1e-3) << "vertex " << i;
  }
  // --altitude-frame msl where the heights do not convert: said on stderr, not only in plan.json.
  const auto msl = plan(base + "--altitude-frame msl --out '" + dir + "/msl'");
  ASSERT_EQ(msl.code, 0) << msl.err;
  EXPECT_NE(msl.err.find("warning: --altitude-frame msl: the map's heights do not convert"), std::string::npos)
      << msl.err;
  EXPECT_EQ(json::parse(torrt::test::slurp(dir + "/msl/plan.json")).at("mission").at("altitude_frame"),
            "relative_to_home");
  const json gp = json::parse(torrt::test::slurp(dir + "/given/plan.json"));
  EXPECT_EQ(gp.at("mission").at("home").at("rule"), "--home");
  EXPECT_DOUBLE_EQ(gp.at("mission").at("home").at("start_above_home_m").get<double>(), 15.0);
  flownFromGround(dir + "/given", -1.0);
  // Home above the start is refused.
  const auto above = plan(base + "--home 85010,447010,20 --out '" + dir + "/above'");
  EXPECT_EQ(above.code, 2);
  EXPECT_NE(above.err.find("is not above home"), std::string::npos) << above.err;
}

// Messages speak in the user's frame: with --map-offset an endpoint outside the C-space is named
// by the coordinates typed and the box in the same frame (not the internal local frame), and
// with --coords lonlat the lon/lat typed is echoed, with a hint when lon and lat are swapped.
TEST(PlanMissionMessages, EndpointErrorsAreInTheFrameTheUserTyped) {
  const std::string dir = torrt::test::tempDir("mission-messages");
  {
    std::ofstream f(dir + "/ground.xyz");
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j <= 80; ++j) f << i * 0.5 << " " << j * 0.5 << " " << (i == 40 && j == 40 ? 3 : 0) << "\n";
  }
  const std::string base = "--map '" + dir +
                           "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 --ceiling 20 "
                           "--safe-dist 1 --position-uncertainty 0.5 --acceptance-radius 0.5 --quiet ";
  const auto out = plan(base + "--start 85005,447005,10 --goal 85100,447010,10 --out '" + dir + "/o'");
  EXPECT_EQ(out.code, 2);
  const std::string line = torrt::test::lastErrorLine(out.err, "torrt_plan");
  EXPECT_NE(line.find("--goal (85100.000, 447010.000, 10.000) is outside the C-space [85000.000, 85040.000] x "
                      "[447000.000, 447040.000]"),
            std::string::npos)
      << out.err;
  EXPECT_EQ(line.find("local frame"), std::string::npos) << out.err;
  if (!haveCs2cs()) GTEST_SKIP() << "cs2cs (proj-bin) is not installed: no lon/lat check";
  const std::vector<LatLon> ll = cs2csForward({torrt::Vec3(85005, 447005, 0), torrt::Vec3(85035, 447035, 0)}, dir);
  ASSERT_EQ(ll.size(), 2u);
  char ends[256];
  std::snprintf(ends, sizeof ends, "--coords lonlat --start %.9f,%.9f,10 --goal %.9f,%.9f,10", ll[0].lon, ll[0].lat,
                ll[1].lat, ll[1].lon);  // the goal typed lat first
  const auto swapped = plan(base + ends + " --out '" + dir + "/s'");
  EXPECT_EQ(swapped.code, 2);
  const std::string sline = torrt::test::lastErrorLine(swapped.err, "torrt_plan");
  char typed[128];
  std::snprintf(typed, sizeof typed, "(typed --goal %.9f,%.9f,10 as lon,lat,alt)", ll[1].lat, ll[1].lon);
  EXPECT_NE(sline.find(typed), std::string::npos) << swapped.err;
  EXPECT_NE(sline.find("with lon and lat swapped"), std::string::npos) << swapped.err;
}

// Waypoints: one blocked by a zone is refused naming the zone (inside an exclusion zone, outside
// every inclusion zone); with --stop-at-waypoints a waypoint repeated in a row, or equal to the
// start, is merged into one stop, as without the flag, instead of an internal error.
TEST(PlanMissionRoute, ZonesAreNamedAndRepeatedStopsMerge) {
  if (!haveCs2cs()) GTEST_SKIP() << "cs2cs (proj-bin) is not installed: the zones are written in lon/lat with it";
  const std::string dir = torrt::test::tempDir("mission-route-zones");
  {
    std::ofstream f(dir + "/ground.xyz");
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j <= 80; ++j) f << i * 0.5 << " " << j * 0.5 << " 0\n";
  }
  const std::string base = "--map '" + dir +
                           "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 --ceiling 20 "
                           "--safe-dist 1 --position-uncertainty 0.5 --acceptance-radius 0.5 --quiet "
                           "--start 85005,447005,10 --goal 85035,447035,10 ";
  const std::vector<torrt::Vec3> pond = {
      {85015, 447015, 0}, {85025, 447015, 0}, {85025, 447025, 0}, {85015, 447025, 0}};
  std::ofstream(dir + "/pond.geojson") << fenceGeoJson(pond, "{\"name\": \"pond\", \"type\": \"exclusion\"}", dir);
  const std::vector<torrt::Vec3> yard = {
      {84999, 446999, 0}, {85039.2, 446999, 0}, {85039.2, 447039.2, 0}, {84999, 447039.2, 0}};
  std::ofstream(dir + "/yard.geojson") << fenceGeoJson(yard, "{\"name\": \"yard\", \"type\": \"inclusion\"}", dir);
  std::ofstream(dir + "/in_pond.csv") << "x_m,y_m,z_m\n85020,447020,10\n";
  const auto in_pond =
      plan(base + "--geofence '" + dir + "/pond.geojson' --waypoints '" + dir + "/in_pond.csv' --out '" + dir + "/p'");
  EXPECT_EQ(in_pond.code, 2);
  EXPECT_NE(in_pond.err.find("waypoint 1 85020,447020,10: inside exclusion zone 0 'pond'"), std::string::npos)
      << in_pond.err;
  std::ofstream(dir + "/outside.csv") << "x_m,y_m,z_m\n85039.5,447020,10\n";
  const auto outside =
      plan(base + "--geofence '" + dir + "/yard.geojson' --waypoints '" + dir + "/outside.csv' --out '" + dir + "/y'");
  EXPECT_EQ(outside.code, 2);
  EXPECT_NE(outside.err.find("waypoint 1 85039.5,447020,10: outside every inclusion zone"), std::string::npos)
      << outside.err;

  // The start repeated, then a waypoint twice: two zero-length legs merged.
  std::ofstream(dir + "/repeated.csv") << "x_m,y_m,z_m\n85005,447005,10\n85030,447010,10\n85030,447010,10\n";
  const auto rep = plan(base + "--stop-at-waypoints --waypoints '" + dir + "/repeated.csv' --out '" + dir + "/r'");
  ASSERT_EQ(rep.code, 0) << rep.err;
  const json pj = json::parse(torrt::test::slurp(dir + "/r/plan.json"));
  EXPECT_EQ(pj.at("route").at("merged_repeated_stops"), 2);
  EXPECT_EQ(pj.at("route").at("legs").size(), 2u);  // start -> waypoint -> goal
  const std::vector<torrt::Vec3> path = readPathCsv(dir + "/r/path.csv");
  ASSERT_GE(path.size(), 3u);
  bool through = false;
  for (const auto& p : path) through = through || (p - torrt::Vec3(85030, 447010, 10)).norm() < 1e-4;
  EXPECT_TRUE(through);
}
