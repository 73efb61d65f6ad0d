// torrt_plan's mission files on AHN3 in absolute RD New coordinates (EPSG:28992): each file read
// as its format requires (nlohmann-json for JSON, the WPL columns, the KML coordinates), every
// position against PROJ's own command-line tool (cs2cs, from proj-bin), the legs' clearance by
// brute force over the map points, and the mission flags' errors.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"

#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kPlan = TORRT_BINARY_DIR "/apps/torrt_plan";
const torrt::Vec3 kAhn3Offset(84808.0, 447412.0, 0.0);  // the PLY header's offset_xyz
constexpr double kMetresPerDegree = 111320.0;           // to express lon/lat differences in metres

torrt::test::CommandResult plan(const std::string& args) {
  return torrt::test::runCommand("'" + kPlan + "' " + args);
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

// The highest map point within 1 m (horizontally) at or below p: the documented home rule, by a scan.
double groundBelow(const std::vector<torrt::Vec3f>& pts, const torrt::Vec3& p) {
  double best = -1e300;
  for (const auto& q : pts)
    if (std::hypot(q.x() - p.x(), q.y() - p.y()) <= 1.0 && q.z() <= p.z()) best = std::max(best, double(q.z()));
  return best;
}

class PlanMission : public ::testing::Test {
 protected:
  void SetUp() override {
    if (torrt::test::dataDir().empty())
      GTEST_SKIP() << "real maps not found: set TORRT_DATA_DIR or place them in ../shared/maps";
    if (!haveCs2cs()) GTEST_SKIP() << "cs2cs (Debian proj-bin) not installed: no independent PROJ check";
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
  const auto r = plan(ahn3("--position-uncertainty 0.5 --acceptance-radius 0.5 --start 84998.8,447503.3,16 "
                           "--goal 84886.8,447636.3,16 --ceiling 20 --seed 2 --out '" + out + "'"));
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
  const double brute = torrt::test::bruteMinClearance(map->points(), torrt::MapKind::Airborne, legs, 0.05, required + 1);
  EXPECT_GE(brute, required - 1e-3);
  EXPECT_GE(m.at("clearance").at("legs_min_clearance_m").get<double>(), required);

  // Home: the ground below the start, by a scan of the points.
  const double home_z = groundBelow(map->points(), legs.front()) + map->offset().z();
  EXPECT_NEAR(m.at("home").at("map_m")[2].get<double>(), home_z, 1e-6);

  // mission.plan (QGroundControl): takeoff, a waypoint per later vertex, land.
  const json qgc = json::parse(torrt::test::slurp(out + "/mission.plan"));
  EXPECT_EQ(qgc.at("fileType"), "Plan");
  EXPECT_EQ(qgc.at("version"), 1);
  EXPECT_EQ(qgc.at("groundStation"), "QGroundControl");
  const json& mission = qgc.at("mission");
  EXPECT_EQ(mission.at("version"), 2);
  EXPECT_TRUE(mission.at("plannedHomePosition")[2].is_null()) << "no MSL altitude is known for RD New + NAP offline";
  EXPECT_LT(metresApart(proj.front(), mission.at("plannedHomePosition")[0], mission.at("plannedHomePosition")[1]), 0.01);
  const json& items = mission.at("items");
  ASSERT_EQ(items.size(), path.size() + 1);
  EXPECT_EQ(items.front().at("command"), 22);
  EXPECT_EQ(items.back().at("command"), 21);
  const double speed = pj.at("smoothing").at("trajectory_length_m").get<double>() /
                       pj.at("smoothing").at("duration_s").get<double>();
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

  // path.kml: one LineString "lon,lat,alt ..." relativeToGround.
  const std::string kml = torrt::test::slurp(out + "/path.kml");
  EXPECT_EQ(kml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">", 0), 0u);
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
    EXPECT_NEAR(alt, path[i].z() - home_z, 1e-3);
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
  const auto r = plan(ahn3(std::string("--coords lonlat --start ") + s + " --goal " + g +
                           " --ceiling 20 --position-uncertainty 0.5 --acceptance-radius 0.5 --mission-end rtl --seed 2 --out '" + out + "'"));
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
  const auto geo = plan("--map '" + dir + "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                        "--start 85005,447005,10 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --quiet --out '" +
                        dir + "/geo'");
  ASSERT_EQ(geo.code, 0) << geo.err;
  const json gp = json::parse(torrt::test::slurp(dir + "/geo/plan.json"));
  EXPECT_DOUBLE_EQ(gp.at("mission").at("clearance").at("required_clearance_m").get<double>(), 2.0 + 2.5 + 1.0 + 1.0);
  EXPECT_GE(gp.at("result").at("min_clearance_m").get<double>(), 6.5);
  EXPECT_EQ(gp.at("mission").at("home").at("map_m")[2], 0.0);
  const auto near = plan("--map '" + dir + "/ground.xyz' --map-offset 85000,447000,0 --crs EPSG:28992 "
                         "--start 85005,447005,5 --goal 85035,447035,10 --ceiling 20 --safe-dist 2 --out '" + dir +
                         "/never'");
  EXPECT_EQ(near.code, 2) << "5 m above the ground is within S + margin = 6.5 m";
  EXPECT_NE(near.err.find("--start"), std::string::npos) << near.err;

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
