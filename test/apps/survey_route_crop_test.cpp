// torrt_plan's corridor crop with a waypoint mission: --crop-margin is centred on the start, the
// goal and every waypoint; a --crop is checked against the corridor in the map's frame after
// --coords lonlat converted it; --crop-margin with --coords lonlat is refused; --export-map never
// overwrites any input tile.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using P = torrt::test::ScenePoint;
std::vector<P> scene() { return torrt::test::pillarWallScene(); }
std::string xyz(const std::vector<P>& pts, double metres_per_unit = 1.0) {
  return torrt::test::sceneXyz(pts, metres_per_unit, 4);
}
std::vector<P> pathCsv(const std::string& file) { return torrt::test::csvPoints(file, 0); }
std::string lastErrorLine(const std::string& err) { return torrt::test::lastErrorLine(err, "torrt_plan"); }

using torrt::test::slurp;

torrt::test::CommandResult plan(const std::string& args) {
  return torrt::test::runCommand(torrt::test::torrtPlanCommand(args));
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

bool inBox(const P& p, const json& box) {
  return p.x >= box[0].get<double>() && p.y >= box[1].get<double>() && p.x <= box[2].get<double>() &&
         p.y <= box[3].get<double>();
}

class SurveyRouteCrop : public ::testing::Test {
 protected:
  std::string dir = torrt::test::tempDir("survey_route_crop");
  std::vector<P> pts = scene();
  std::string map = dir + "/scene.xyz";
  void SetUp() override { write(map, xyz(pts)); }
};

TEST_F(SurveyRouteCrop, CropMarginKeepsEveryWaypointInThePlanningBox) {
  // Start and goal at y = 15: a 4 m margin around them alone would keep y in [11, 19] and leave
  // the waypoints at y = 22 and y = 8 outside the C-space.
  write(dir + "/wp.csv", "x_m,y_m,z_m\n15,22,4\n45,8,4\n");
  const std::vector<P> wps = {{15, 22, 4}, {45, 8, 4}};
  const std::string common = "--map '" + map +
                             "' --map-kind full3d --start 5,15,4 --goal 55,15,4 --step-size 2 "
                             "--safe-dist 1.2 --waypoints '" +
                             dir + "/wp.csv' --quiet";
  for (const bool home : {false, true}) {
    const std::string out = dir + (home ? "/home" : "/route");
    const auto r = plan(common + (home ? " --return-home" : "") + " --crop-margin 4 --out '" + out + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(slurp(out + "/plan.json"));
    const json& crop = j.at("map").at("crop");
    const json& box = crop.at("box_m");
    // The crop is the corridor's box (start, goal, waypoints) grown by 4 m, and it dropped points.
    EXPECT_DOUBLE_EQ(box[0].get<double>(), 5 - 4.0);
    EXPECT_DOUBLE_EQ(box[1].get<double>(), 8 - 4.0);
    EXPECT_DOUBLE_EQ(box[2].get<double>(), 55 + 4.0);
    EXPECT_DOUBLE_EQ(box[3].get<double>(), 22 + 4.0);
    EXPECT_LT(j.at("map").at("points").get<double>(), double(pts.size()));
    const json& planning = crop.at("planning_box_m");
    for (const P& w : wps) EXPECT_TRUE(inBox(w, planning)) << w.x << "," << w.y << " outside " << planning.dump();
    // Every stop is a vertex of path.csv, and the whole path keeps to the planning box.
    const std::vector<P> path = pathCsv(out + "/path.csv");
    ASSERT_GE(path.size(), 4u);
    for (const P& w : wps) {
      bool found = false;
      for (const P& p : path) found = found || (std::hypot(p.x - w.x, p.y - w.y) < 1e-3 && std::fabs(p.z - w.z) < 1e-3);
      EXPECT_TRUE(found) << "waypoint " << w.x << "," << w.y << " not on path.csv";
    }
    for (const P& p : path) EXPECT_TRUE(inBox(p, planning)) << p.x << "," << p.y;
    if (home) {
      EXPECT_NEAR(path.back().x, 5, 1e-3);
      EXPECT_NEAR(path.back().y, 15, 1e-3);
    }
  }
  // A --crop that leaves a waypoint out is refused before planning, naming the waypoint.
  const auto narrow = plan(common + " --crop 0,10,60,20 --out '" + dir + "/narrow'");
  EXPECT_EQ(narrow.code, 2) << narrow.err;
  EXPECT_NE(lastErrorLine(narrow.err).find("15,22,4 is within S + one height cell"), std::string::npos) << narrow.err;
  EXPECT_FALSE(fs::exists(dir + "/narrow"));
}

TEST_F(SurveyRouteCrop, LonLatPointsMeetTheCropInTheMapFrame) {
  // The scene placed in RD New (EPSG:28992). The lon/lat of two map points: home (the start's
  // position) of a plan in map coordinates, one plan from each end.
  const std::string geo = "--map '" + map +
                          "' --map-offset 85000,447000,0 --crs EPSG:28992 --map-kind full3d "
                          "--step-size 2 --safe-dist 1.2 --quiet";
  auto lonLatOf = [&](const std::string& from, const std::string& to, const std::string& out) {
    const auto r = plan(geo + " --start " + from + " --goal " + to + " --out '" + dir + "/" + out + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    const json h = json::parse(slurp(dir + "/" + out + "/plan.json")).at("mission").at("home");
    char b[96];
    std::snprintf(b, sizeof b, "%.12f,%.12f,8", h.at("lon_deg").get<double>(), h.at("lat_deg").get<double>());
    return std::string(b);
  };
  const std::string a = lonLatOf("85008,447015,8", "85020,447015,8", "a");
  const std::string b = lonLatOf("85020,447015,8", "85008,447015,8", "b");
  ASSERT_FALSE(HasFailure());
  // --crop is in the map's frame: the converted start and goal lie well inside it.
  const std::string lonlat = geo + " --coords lonlat --start " + a + " --goal " + b;
  const auto r = plan(lonlat + " --crop 85000,447005,85060,447025 --out '" + dir + "/ll'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<P> path = pathCsv(dir + "/ll/path.csv");
  ASSERT_GE(path.size(), 2u);
  EXPECT_LT(std::hypot(path.front().x - 85008, path.front().y - 447015), 0.01);
  EXPECT_LT(std::hypot(path.back().x - 85020, path.back().y - 447015), 0.01);
  const json crop = json::parse(slurp(dir + "/ll/plan.json")).at("map").at("crop");
  EXPECT_TRUE(inBox(path.front(), crop.at("planning_box_m")));
  // A crop that leaves the converted start out is refused, naming the start in the map's frame.
  const auto out = plan(lonlat + " --crop 85010,447005,85060,447025 --out '" + dir + "/ll_out'");
  EXPECT_EQ(out.code, 2) << out.err;
  EXPECT_NE(lastErrorLine(out.err).find("85008"), std::string::npos) << out.err;
  // --crop-margin would be centred on lon/lat points that convert only once the map is loaded.
  const auto margin = plan(lonlat + " --crop-margin 10 --out '" + dir + "/ll_margin'");
  EXPECT_EQ(margin.code, 2) << margin.err;
  EXPECT_NE(lastErrorLine(margin.err).find("--crop-margin: not with --coords lonlat"), std::string::npos) << margin.err;
  EXPECT_FALSE(fs::exists(dir + "/ll_margin"));
}

TEST_F(SurveyRouteCrop, ExportMapNeverOverwritesAnyTile) {
  fs::create_directories(dir + "/tiles");
  std::vector<P> west, east;
  for (const P& p : pts) (p.x < 30 ? west : east).push_back(p);
  write(dir + "/tiles/w.xyz", xyz(west));
  write(dir + "/tiles/e.xyz", xyz(east));
  const std::string w = dir + "/tiles/w.xyz", e = dir + "/tiles/e.xyz";
  const std::string before_w = slurp(w), before_e = slurp(e);
  for (const std::string& maps : {"--map '" + w + "' --map '" + e + "'", "--map '" + dir + "/tiles'"})
    for (const std::string& target : {w, e}) {
      const auto r = plan(maps + " --analyze-only --quiet --export-map '" + target + "' --out '" + dir + "/o'");
      EXPECT_EQ(r.code, 2) << maps << " -> " << target << ": " << r.err;
      EXPECT_NE(lastErrorLine(r.err).find("is the input map " + target), std::string::npos) << r.err;
    }
  EXPECT_EQ(slurp(w), before_w);
  EXPECT_EQ(slurp(e), before_e);
  EXPECT_FALSE(fs::exists(dir + "/o"));
  // Another name beside the tiles is written, and its note names both tiles on one line.
  const auto ok = plan("--map '" + dir + "/tiles' --analyze-only --quiet --export-map '" + dir +
                       "/merged.xyz' --out '" + dir + "/o'");
  ASSERT_EQ(ok.code, 0) << ok.err;
  std::istringstream in(slurp(dir + "/merged.xyz"));
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("e.xyz, "), std::string::npos) << first;
  EXPECT_NE(first.find("w.xyz"), std::string::npos) << first;
}

}  // namespace
