// The mission exports: the schema fields ground stations read, the coordinates they carry, the
// altitude frames, RFC 7946 rings, well-formed KML and byte-identical output.
#include "torrt/core/error.hpp"
#include "torrt/geo/mission.hpp"

#include "support/data.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>
#include <fstream>
#include <regex>
#include <sstream>

using namespace torrt;
using nlohmann::json;

namespace {

// A mission over Delft in RD New: map heights in NAP, home on the ground at -2 m NAP.
Mission delftMission() {
  Mission m;
  m.waypoints_m = {
      {85000.0, 446000.0, 8.0}, {85040.0, 446030.0, 20.0}, {85100.0, 446100.0, 25.5}, {85160.0, 446180.0, 12.25}};
  m.home_height_m = -2.0;
  m.cruise_speed_mps = 6.0;
  m.hover_speed_mps = 3.0;
  m.acceptance_radius_m = 0.75;
  m.name = "delft <test> & co";
  GeoZone tower;  // clockwise ring with an altitude band
  tower.name = "tower";
  tower.ring = {{4.3680, 52.0000}, {4.3690, 51.9990}, {4.3680, 51.9985}, {4.3670, 51.9990}};
  tower.min_alt_m = 0.0;
  tower.max_alt_m = 60.0;
  GeoZone field;  // counter-clockwise, unbounded
  field.kind = ZoneKind::Inclusion;
  field.ring = {{4.360, 51.995}, {4.375, 51.995}, {4.375, 52.005}, {4.360, 52.005}};
  m.zones = {tower, field};
  return m;
}

const GeoTransform& rdNew() {
  static const GeoTransform t("EPSG:28992", Vec3(85000.0, 446000.0, 0.0));
  return t;
}

double twiceSignedArea(const json& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    a += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
         ring[i + 1][0].get<double>() * ring[i][1].get<double>();
  }
  return a;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    out.push_back(l);
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

TEST(QgcPlan, HasTheSchemaFieldsWithTheRightTypes) {
  const Mission mission = delftMission();
  const GeoMission g = georeference(mission, rdNew());
  const json plan = json::parse(qgcPlanJson(g));
  EXPECT_EQ(plan.at("fileType"), "Plan");
  EXPECT_TRUE(plan.at("version").is_number_integer());
  EXPECT_EQ(plan.at("groundStation"), "QGroundControl");
  const json& m = plan.at("mission");
  EXPECT_EQ(m.at("version"), 2);
  EXPECT_EQ(m.at("firmwareType"), 12);  // MAV_AUTOPILOT_PX4
  EXPECT_EQ(m.at("vehicleType"), 2);    // MAV_TYPE_QUADROTOR
  EXPECT_EQ(m.at("cruiseSpeed").get<double>(), 6.0);
  EXPECT_EQ(m.at("hoverSpeed").get<double>(), 3.0);
  EXPECT_EQ(m.at("globalPlanAltitudeMode"), 1);
  const json& home = m.at("plannedHomePosition");
  ASSERT_TRUE(home.is_array());
  ASSERT_EQ(home.size(), 3u);
  EXPECT_NEAR(home[0].get<double>(), 52.0, 0.05);  // latitude first
  EXPECT_NEAR(home[1].get<double>(), 4.37, 0.05);
  EXPECT_TRUE(home[2].is_null());  // NAP does not convert: no made-up AMSL altitude

  const json& items = m.at("items");
  ASSERT_EQ(items.size(), mission.waypoints_m.size() + 1);  // takeoff, 3 waypoints, land
  for (std::size_t i = 0; i < items.size(); ++i) {
    const json& it = items[i];
    EXPECT_EQ(it.at("type"), "SimpleItem");
    EXPECT_TRUE(it.at("autoContinue").is_boolean());
    EXPECT_EQ(it.at("doJumpId"), static_cast<int>(i + 1));
    EXPECT_EQ(it.at("frame"), 3);  // MAV_FRAME_GLOBAL_RELATIVE_ALT
    ASSERT_EQ(it.at("params").size(), 7u);
    EXPECT_TRUE(it.at("AMSLAltAboveTerrain").is_null());
    EXPECT_EQ(it.at("AltitudeMode"), 1);
    EXPECT_EQ(it.at("Altitude").get<double>(), it.at("params")[6].get<double>());
  }
  EXPECT_EQ(items.front().at("command"), 22);
  EXPECT_EQ(items.back().at("command"), 21);
  for (std::size_t i = 1; i + 1 < items.size(); ++i) {
    const json& p = items[i].at("params");
    EXPECT_EQ(items[i].at("command"), 16);
    EXPECT_EQ(p[1].get<double>(), 0.75);  // acceptance radius
    const LonLat ll = rdNew().toLonLat(mission.waypoints_m[i]);
    EXPECT_NEAR(p[4].get<double>(), ll.lat_deg, 1e-8);  // 1e-8 deg ~ 1 mm
    EXPECT_NEAR(p[5].get<double>(), ll.lon_deg, 1e-8);
    EXPECT_NEAR(p[6].get<double>(), mission.waypoints_m[i].z() + 2.0, 1e-9);  // above home
  }
  EXPECT_NEAR(items.front().at("params")[6].get<double>(), 10.0, 1e-9);  // takeoff to the start

  const json& fence = plan.at("geoFence");
  EXPECT_EQ(fence.at("version"), 2);
  EXPECT_TRUE(fence.at("circles").is_array() && fence.at("circles").empty());
  ASSERT_EQ(fence.at("polygons").size(), 2u);
  EXPECT_EQ(fence["polygons"][0].at("inclusion"), false);
  EXPECT_EQ(fence["polygons"][1].at("inclusion"), true);
  EXPECT_EQ(fence["polygons"][0].at("version"), 1);
  EXPECT_NEAR(fence["polygons"][0].at("polygon")[0][0].get<double>(), 52.0, 1e-12);  // [lat, lon]
  EXPECT_NEAR(fence["polygons"][0].at("polygon")[0][1].get<double>(), 4.368, 1e-12);
  EXPECT_TRUE(plan.at("rallyPoints").at("points").is_array());
  EXPECT_EQ(plan.at("rallyPoints").at("version"), 2);
}

TEST(QgcPlan, ReturnToLaunchEndsTheMission) {
  Mission mission = delftMission();
  mission.end = MissionEnd::ReturnToLaunch;
  mission.autopilot = Autopilot::ArduPilot;
  const json plan = json::parse(qgcPlanJson(georeference(mission, rdNew())));
  EXPECT_EQ(plan["mission"]["firmwareType"], 3);
  const json& last = plan["mission"]["items"].back();
  EXPECT_EQ(last.at("command"), 20);
  EXPECT_EQ(last.at("frame"), 2);
}

TEST(QgcPlan, ReportsTheLostAltitudeBandsAndTheRelativeFrame) {
  Mission mission = delftMission();
  mission.absolute_altitude = true;  // asked for, but NAP does not convert
  const GeoMission g = georeference(mission, rdNew());
  EXPECT_EQ(g.altitude_frame, AltitudeFrame::RelativeToHome);
  std::string all;
  for (const std::string& n : g.notes) {
    all += n + "\n";
  }
  EXPECT_NE(all.find("polygon 0 'tower' lost its altitude band"), std::string::npos) << all;
  EXPECT_EQ(all.find("polygon 1"), std::string::npos) << all;  // unbounded: nothing lost
  EXPECT_NE(all.find("absolute altitudes were asked for"), std::string::npos) << all;
  EXPECT_EQ(json::parse(qgcPlanJson(g))["mission"]["items"][1]["frame"], 3);
}

TEST(QgcPlan, AbsoluteAltitudesWhereTheDatumConverts) {
  Mission mission;
  mission.waypoints_m = {{500000.0, 5760000.0, 30.0}, {500050.0, 5760040.0, 45.0}};
  mission.home_height_m = 12.0;
  mission.absolute_altitude = true;
  const GeoTransform t("EPSG:32631+5773", mission.waypoints_m.front());
  ASSERT_TRUE(t.hasAbsoluteAltitude());
  const GeoMission g = georeference(mission, t);
  EXPECT_EQ(g.altitude_frame, AltitudeFrame::Msl);
  const json plan = json::parse(qgcPlanJson(g));
  EXPECT_EQ(plan["mission"]["globalPlanAltitudeMode"], 2);
  EXPECT_NEAR(plan["mission"]["plannedHomePosition"][2].get<double>(), 12.0, 1e-6);
  const json& wp = plan["mission"]["items"][1];
  EXPECT_EQ(wp["frame"], 0);  // MAV_FRAME_GLOBAL
  EXPECT_EQ(wp["AltitudeMode"], 2);
  EXPECT_NEAR(wp["params"][6].get<double>(), 45.0, 1e-6);
  // GeoJSON carries ellipsoid heights (~45 m above EGM96 here), KML "absolute" EGM96 heights.
  const json gj = json::parse(pathGeoJson(g));
  const json& line = gj["features"][0]["geometry"]["coordinates"];
  ASSERT_EQ(line[1].size(), 3u);
  EXPECT_NEAR(line[1][2].get<double>(), t.ellipsoidHeight(mission.waypoints_m[1]), 1e-3);
  EXPECT_NE(pathKml(g).find("<altitudeMode>absolute</altitudeMode>"), std::string::npos);
  const std::vector<std::string> wpl = lines(qgcWplText(g));
  EXPECT_EQ(split(wpl[1], '\t')[2], "0");        // home: MAV_FRAME_GLOBAL
  EXPECT_EQ(split(wpl[1], '\t')[10], "12.000");  // its AMSL altitude
}

TEST(QgcWpl, HasTwelveTabSeparatedColumnsAndHomeFirst) {
  const Mission mission = delftMission();
  const GeoMission g = georeference(mission, rdNew());
  const std::vector<std::string> l = lines(qgcWplText(g));
  ASSERT_EQ(l.size(), 1 + 1 + mission.waypoints_m.size() + 1);  // header, home, takeoff + 3, land
  EXPECT_EQ(l[0], "QGC WPL 110");
  const std::vector<int> commands = {16, 22, 16, 16, 16, 21};
  const std::regex degrees(R"(-?\d+\.\d{9})");
  for (std::size_t i = 1; i < l.size(); ++i) {
    const std::vector<std::string> c = split(l[i], '\t');
    ASSERT_EQ(c.size(), 12u) << l[i];
    EXPECT_EQ(c[0], std::to_string(i - 1));
    EXPECT_EQ(c[1], i == 1 ? "1" : "0");
    EXPECT_EQ(std::stoi(c[3]), commands[i - 1]);
    EXPECT_TRUE(std::regex_match(c[8], degrees)) << c[8];
    EXPECT_TRUE(std::regex_match(c[9], degrees)) << c[9];
    EXPECT_NEAR(std::stod(c[8]), 52.0, 0.05);  // latitude column, then longitude
    EXPECT_NEAR(std::stod(c[9]), 4.37, 0.05);
    EXPECT_EQ(c[11], "1");
  }
  EXPECT_EQ(split(l[1], '\t')[2], "3");  // home: 0 m relative to home (no AMSL known)
  EXPECT_EQ(split(l[1], '\t')[10], "0.000");
  EXPECT_EQ(split(l[3], '\t')[5], "0.750");    // param 2: acceptance radius
  EXPECT_EQ(split(l[3], '\t')[10], "22.000");  // 20 m NAP, home at -2 m
}

TEST(PathGeoJson, IsRfc7946) {
  const Mission mission = delftMission();
  const GeoMission g = georeference(mission, rdNew());
  const json doc = json::parse(pathGeoJson(g));
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  const json& f = doc.at("features");
  ASSERT_EQ(f.size(), 1 + 1 + mission.waypoints_m.size() + mission.zones.size());
  EXPECT_EQ(f[0]["geometry"]["type"], "LineString");
  const json& line = f[0]["geometry"]["coordinates"];
  ASSERT_EQ(line.size(), mission.waypoints_m.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    ASSERT_EQ(line[i].size(), 2u);  // no ellipsoid height known: 2D positions
    const LonLat ll = rdNew().toLonLat(mission.waypoints_m[i]);
    EXPECT_NEAR(line[i][0].get<double>(), ll.lon_deg, 1e-8);  // longitude first
    EXPECT_NEAR(line[i][1].get<double>(), ll.lat_deg, 1e-8);
  }
  EXPECT_NE(f[0]["properties"]["altitude_reference"].get<std::string>().find("relative to home"), std::string::npos);
  EXPECT_NEAR(f[0]["properties"]["alt_rel_home_m"][2].get<double>(), 27.5, 1e-9);
  EXPECT_EQ(f[1]["properties"]["role"], "home");
  EXPECT_EQ(f[1]["geometry"]["type"], "Point");
  std::size_t polygons = 0;
  for (const json& feat : f) {
    if (feat["geometry"]["type"] != "Polygon") {
      continue;
    }
    ++polygons;
    const json& ring = feat["geometry"]["coordinates"][0];
    ASSERT_GE(ring.size(), 4u);
    EXPECT_EQ(ring.front(), ring.back());   // closed
    EXPECT_GT(twiceSignedArea(ring), 0.0);  // exterior ring counter-clockwise
  }
  EXPECT_EQ(polygons, 2u);
  const json& tower = f[f.size() - 2]["properties"];
  EXPECT_EQ(tower["type"], "exclusion");
  EXPECT_EQ(tower["max_alt_m"].get<double>(), 60.0);
  EXPECT_EQ(tower["max_alt_rel_home_m"].get<double>(), 62.0);
  EXPECT_TRUE(f.back()["properties"]["max_alt_m"].is_null());  // unbounded
}

TEST(PathKml, IsWellFormedKml22) {
  const GeoMission g = georeference(delftMission(), rdNew());
  const std::string kml = pathKml(g);
  EXPECT_NE(kml.find("<kml xmlns=\"http://www.opengis.net/kml/2.2\">"), std::string::npos);
  EXPECT_NE(kml.find("<altitudeMode>relativeToGround</altitudeMode>"), std::string::npos);
  EXPECT_EQ(kml.find("absolute"), std::string::npos);
  EXPECT_NE(kml.find("delft &lt;test&gt; &amp; co"), std::string::npos);
  // Tags balance (a small check of our own) ...
  std::vector<std::string> open;
  const std::regex tag(R"(<(/?)([A-Za-z][A-Za-z0-9:]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(kml.begin(), kml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[2];
    if ((*it)[1] == "/") {
      ASSERT_FALSE(open.empty()) << name;
      EXPECT_EQ(open.back(), name);
      open.pop_back();
    } else if ((*it)[3] != "/") {
      open.push_back(name);
    }
  }
  EXPECT_TRUE(open.empty());
  // ... and an independent XML parser where one is installed.
  if (test::runCommand("command -v python3").code != 0) {
    GTEST_SKIP() << "python3 not found: XML parser check skipped";
  }
  const std::string path = test::tempDir("geo_kml") + "/path.kml";
  std::ofstream(path) << kml;
  const test::CommandResult r = test::runCommand(
      "python3 -c \"import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); "
      "print(len(d.getElementsByTagName('Placemark')))\" " +
      path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "7\n");  // the path, 4 waypoints, 2 zones
}

TEST(MissionExports, AreDeterministic) {
  const Mission mission = delftMission();
  const GeoMission a = georeference(mission, rdNew());
  const GeoTransform other("EPSG:28992", Vec3(85000.0, 446000.0, 0.0));
  const GeoMission b = georeference(mission, other);
  EXPECT_EQ(qgcPlanJson(a), qgcPlanJson(b));
  EXPECT_EQ(qgcWplText(a), qgcWplText(b));
  EXPECT_EQ(pathGeoJson(a), pathGeoJson(b));
  EXPECT_EQ(pathKml(a), pathKml(b));
  // Degrees with 9 decimals at most, so the bytes do not depend on the last bits of a double.
  const std::regex long_number(R"(\d+\.\d{10,})");
  EXPECT_FALSE(std::regex_search(qgcPlanJson(a), long_number));
  EXPECT_FALSE(std::regex_search(pathGeoJson(a), long_number));
}

TEST(MissionExports, RejectInvalidMissions) {
  Mission m = delftMission();
  m.waypoints_m.resize(1);
  EXPECT_THROW(georeference(m, rdNew()), InvalidArgument);
  m = delftMission();
  m.acceptance_radius_m = 0.0;
  EXPECT_THROW(georeference(m, rdNew()), InvalidArgument);
  m = delftMission();
  m.zones[0].min_alt_m = 100.0;  // above max_alt_m
  EXPECT_THROW(georeference(m, rdNew()), InvalidArgument);
  m = delftMission();
  m.waypoints_m[1].x() = std::nan("");
  EXPECT_THROW(georeference(m, rdNew()), InvalidArgument);
}

TEST(MissionExports, NamesThatAreNotUtf8StayValidText) {
  Mission mission = delftMission();
  mission.name = "caf\xE9.ply";  // a Latin-1 file name
  mission.zones[0].name = "to\xFFwer";
  const GeoMission g = georeference(mission, rdNew());
  const json doc = json::parse(pathGeoJson(g));                                // parsing checks the UTF-8
  EXPECT_EQ(doc["features"][0]["properties"]["name"], "caf\xEF\xBF\xBD.ply");  // U+FFFD
  const std::string kml = pathKml(g);
  EXPECT_NE(kml.find("<name>caf\xEF\xBF\xBD.ply</name>"), std::string::npos);
  EXPECT_EQ(kml.find("\xE9"), std::string::npos);
  EXPECT_EQ(kml.find("\xFF"), std::string::npos);
}

namespace {

// PROJ's own command-line tool, independent of torrt's GeoTransform: RD New -> WGS84 (cs2cs
// writes latitude first, the CRS's axis order). {lat, lon} per point.
std::vector<std::pair<double, double>> cs2csLatLon(const std::vector<Vec3>& rd) {
  const std::string file = test::tempDir("geo_cs2cs") + "/rd.txt";
  {
    std::ofstream f(file);
    f.precision(12);
    for (const Vec3& p : rd) f << p.x() << ' ' << p.y() << " 0\n";
  }
  const test::CommandResult r = test::runCommand("cs2cs -f %.11f EPSG:28992 EPSG:4326 < '" + file + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<std::pair<double, double>> out;
  double lat = 0, lon = 0, h = 0;
  while (in >> lat >> lon >> h) out.emplace_back(lat, lon);
  EXPECT_EQ(out.size(), rd.size()) << r.out;
  return out;
}

// Metres between two WGS84 positions a few metres apart (local equirectangular).
double metresApart(const std::pair<double, double>& a, double lat, double lon) {
  constexpr double kMetresPerDegree = 111320.0;
  const double dn = (a.first - lat) * kMetresPerDegree;
  const double de = (a.second - lon) * kMetresPerDegree * std::cos(a.first * M_PI / 180.0);
  return std::hypot(dn, de);
}

}  // namespace

TEST(MissionExports, PositionsAgreeWithCs2csWithinOneCentimetre) {
  // Every exported position against cs2cs, not against the transform the writers use (the
  // real-map check in test_plan_mission does the same on AHN3; this one needs no map).
  if (test::runCommand("command -v cs2cs").code != 0) {
    if (std::getenv("TORRT_REQUIRE_DATA") != nullptr && std::string(std::getenv("TORRT_REQUIRE_DATA")) != "0")
      FAIL() << "cs2cs not found (apt-get install proj-bin) and TORRT_REQUIRE_DATA is set";
    GTEST_SKIP() << "cs2cs not found: apt-get install proj-bin";
  }
  const Mission mission = delftMission();
  const GeoMission g = georeference(mission, rdNew());
  const std::vector<std::pair<double, double>> proj = cs2csLatLon(mission.waypoints_m);
  ASSERT_EQ(proj.size(), mission.waypoints_m.size());
  const std::size_t n = proj.size();

  const json plan = json::parse(qgcPlanJson(g));
  const json& m = plan.at("mission");
  EXPECT_LT(metresApart(proj[0], m.at("plannedHomePosition")[0], m.at("plannedHomePosition")[1]),
            0.01);                    // home below the start
  const json& items = m.at("items");  // takeoff (at the start), waypoints 1..n-1, land
  ASSERT_EQ(items.size(), n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const json& p = items[i].at("params");
    EXPECT_LT(metresApart(proj[i], p[4], p[5]), 0.01) << "QGC item " << i;
  }

  const std::vector<std::string> wpl = lines(qgcWplText(g));  // header, home, takeoff, ..., land
  ASSERT_EQ(wpl.size(), n + 3);
  EXPECT_LT(metresApart(proj[0], std::stod(split(wpl[1], '\t')[8]), std::stod(split(wpl[1], '\t')[9])), 0.01);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<std::string> c = split(wpl[i + 2], '\t');
    EXPECT_LT(metresApart(proj[i], std::stod(c[8]), std::stod(c[9])), 0.01) << "WPL row " << i + 2;
  }

  const json gj = json::parse(pathGeoJson(g));
  const json& line = gj.at("features")[0].at("geometry").at("coordinates");
  ASSERT_EQ(line.size(), n);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_LT(metresApart(proj[i], line[i][1], line[i][0]), 0.01) << "GeoJSON vertex " << i;  // [lon, lat]

  // KML: the LineString's "lon,lat,alt" tuples.
  const std::string kml = pathKml(g);
  const auto ls = kml.find("<LineString>");
  ASSERT_NE(ls, std::string::npos);
  const auto c0 = kml.find("<coordinates>", ls), c1 = kml.find("</coordinates>", ls);
  ASSERT_TRUE(c0 != std::string::npos && c1 != std::string::npos && c0 < c1);
  std::istringstream tuples(kml.substr(c0 + 13, c1 - c0 - 13));
  std::size_t i = 0;
  for (std::string t; tuples >> t; ++i) {
    const std::vector<std::string> v = split(t, ',');
    ASSERT_EQ(v.size(), 3u) << t;
    ASSERT_LT(i, n);
    EXPECT_LT(metresApart(proj[i], std::stod(v[1]), std::stod(v[0])), 0.01) << "KML vertex " << i;
  }
  EXPECT_EQ(i, n);
}
