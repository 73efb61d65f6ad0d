// torrt_fly's survey map flags (common/map_flags): units, tiles (repeated --map or a directory),
// the corridor crop around the trajectory, flight.json's "map" record, and one-line errors.
// The flown clearance is checked against brute force over every point of the file.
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
  return torrt::test::sceneXyz(pts, metres_per_unit, 5);
}
std::vector<P> flown(const std::string& file) { return torrt::test::csvPoints(file, 1); }
double clearance(const std::vector<P>& path, const std::vector<P>& pts) {
  return torrt::test::bruteSegmentClearance(path, pts);
}
std::string lastErrorLine(const std::string& err) { return torrt::test::lastErrorLine(err, "torrt_fly"); }

const std::string kFly = TORRT_BINARY_DIR "/apps/torrt_fly";
using torrt::test::slurp;

torrt::test::CommandResult fly(const std::string& args) { return torrt::test::runCommand("'" + kFly + "' " + args); }

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string quinticCsv(double T, const P& a, const P& b) { return torrt::test::quinticTrajectoryCsv(T, a, b); }

class FlyMapFlags : public ::testing::Test {
 protected:
  std::string dir = torrt::test::tempDir("fly_map_flags");
  std::vector<P> pts = scene();
  std::string map = dir + "/scene.xyz", traj = dir + "/trajectory.csv";
  // Through the gap, 1.3 m over the floor: the floor is the closest point.
  const std::string common = " --map-kind full3d --safe-dist 1.2 --quiet";
  void SetUp() override {
    write(map, xyz(pts));
    write(traj, quinticCsv(12.0, {5, 15, 1.3}, {55, 15, 1.3}));
  }
  json flight(const std::string& maps, const std::string& out, const std::string& extra = "") {
    const auto r = fly("--trajectory '" + traj + "' " + maps + common + extra + " --out '" + dir + "/" + out + "'");
    EXPECT_EQ(r.code, 0) << maps << extra << ": " << r.err;
    return json::parse(slurp(dir + "/" + out + "/flight.json"));
  }
};

TEST_F(FlyMapFlags, FeetTilesAndACropGiveTheMetreMapsClearance) {
  const json whole = flight("--map '" + map + "'", "whole");
  const double c = whole.at("clearance").at("min_clearance_m").get<double>();
  const double truth = clearance(flown(dir + "/whole/flight.csv"), pts);
  EXPECT_NEAR(c, truth, 2e-6);  // flight.csv rounds to 1 um
  EXPECT_LT(c, 1.35);           // within S + one height cell: a crop's clearance is exact here
  EXPECT_EQ(whole.at("map").at("unit_to_m").get<double>(), 1.0);
  EXPECT_TRUE(whole.at("map").at("crs").is_null());
  EXPECT_EQ(whole.at("map").at("points").get<double>(), double(pts.size()));

  // The same scene in international feet, read with --units ft: metres again.
  write(dir + "/scene_ft.xyz", xyz(pts, 0.3048));
  const json ft = flight("--map '" + dir + "/scene_ft.xyz' --units ft", "ft");
  EXPECT_NEAR(ft.at("clearance").at("min_clearance_m").get<double>(), c, 1e-5);  // 1e-5 ft rounding
  EXPECT_EQ(ft.at("map").at("unit_to_m").get<double>(), 0.3048);
  EXPECT_EQ(ft.at("map").at("vertical_unit_to_m").get<double>(), 0.3048);
  EXPECT_NEAR(ft.at("map").at("bounds").at("max_m")[0].get<double>(), 60.0, 1e-5);
  // Without --units the feet file reads 3.28 times too large.
  const json ft_raw = flight("--map '" + dir + "/scene_ft.xyz'", "ft_raw");
  EXPECT_NEAR(ft_raw.at("map").at("bounds").at("max_m")[0].get<double>(), 60.0 / 0.3048, 1e-4);

  // Two tiles, as repeated --map or as a directory: the merged file's numbers.
  fs::create_directories(dir + "/tiles");
  std::vector<P> west, east;
  for (const P& p : pts) (p.x < 30 ? west : east).push_back(p);
  write(dir + "/tiles/w.xyz", xyz(west));
  write(dir + "/tiles/e.xyz", xyz(east));
  for (const auto& [maps, out] : std::vector<std::pair<std::string, std::string>>{
           {"--map '" + dir + "/tiles/w.xyz' --map '" + dir + "/tiles/e.xyz'", "two"},
           {"--map '" + dir + "/tiles'", "dir"}}) {
    const json t = flight(maps, out);
    EXPECT_EQ(t.at("clearance").at("min_clearance_m").get<double>(), c) << out;
    EXPECT_EQ(t.at("clearance").at("planned_min_clearance_m").get<double>(),
              whole.at("clearance").at("planned_min_clearance_m").get<double>())
        << out;
    EXPECT_EQ(t.at("map").at("points").get<double>(), double(pts.size())) << out;
    EXPECT_EQ(t.at("map").at("file").at("files").size(), 2u) << out;
    EXPECT_EQ(t.at("clearance").at("map").get<std::string>().find('\n'), std::string::npos) << out;
  }

  // --crop-margin around the trajectory's samples: fewer points, the crop recorded, the same
  // clearance (below S + one cell it is exact for the whole file).
  const json crop = flight("--map '" + map + "'", "crop", " --crop-margin 5");
  EXPECT_LT(crop.at("map").at("points").get<double>(), 0.6 * double(pts.size()));
  const json& box = crop.at("map").at("crop").at("box_m");
  EXPECT_DOUBLE_EQ(box[1].get<double>(), 15 - 5.0);
  EXPECT_DOUBLE_EQ(box[3].get<double>(), 15 + 5.0);
  EXPECT_NEAR(crop.at("map").at("crop").at("keep_beyond_planning_box_m").get<double>(), 1.2 + 0.15, 1e-12);
  EXPECT_EQ(crop.at("clearance").at("min_clearance_m").get<double>(), c);
  EXPECT_EQ(crop.at("clearance").at("samples_outside_map").get<double>(), 0.0);

  // Without --map flight.json says so.
  const auto bare = fly("--trajectory '" + traj + "' --quiet --out '" + dir + "/bare'");
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_TRUE(json::parse(slurp(dir + "/bare/flight.json")).at("map").is_null());
}

TEST_F(FlyMapFlags, BadMapFlagsAreOneLineErrors) {
  const std::string m = "--trajectory '" + traj + "' --map '" + map + "' --quiet --out '" + dir + "/bad'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --units yard", "--units: 'yard' is not m, ft, us-ft"},
      {" --vertical-units -2", "--vertical-units: '-2'"},
      {" --classes 2,300", "--classes: '300' in '2,300' is not a class code"},
      {" --crop 1,2,3", "--crop: '1,2,3' is not X0,Y0,X1,Y1"},
      {" --crop 0,0,60,30 --crop-margin 5", "--crop and --crop-margin: give one of them"},
      {" --crop-margin -1", "--crop-margin: '-1' must be > 0 m"},
      // The trajectory runs along y = 15 from x = 5: a 0.5 m margin is narrower than S + one cell
      // on each side, and a crop from x = 6 leaves the start out.
      {" --safe-dist 1.2 --crop-margin 0.5",
       "--crop/--crop-margin: the crop is narrower than 2 x (S + one height cell)"},
      {" --safe-dist 1.2 --crop 6,0,60,30", "--crop/--crop-margin: 5,15,1.3 is within S + one height cell"},
  };
  for (const auto& [flags, needle] : cases) {
    const auto r = fly(m + flags);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.err;
    EXPECT_NE(lastErrorLine(r.err).find(needle), std::string::npos) << flags << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/bad")) << flags;
  }
  // The map flags need a map.
  const auto no_map = fly("--trajectory '" + traj + "' --units ft --quiet --out '" + dir + "/bad'");
  EXPECT_EQ(no_map.code, 2) << no_map.err;
  EXPECT_NE(lastErrorLine(no_map.err).find("--units: needs --map"), std::string::npos) << no_map.err;
  // A class request on a file without classes names the file (exit 3).
  const auto cls = fly(m + " --drop-classes 7");
  EXPECT_EQ(cls.code, 3) << cls.err;
  EXPECT_NE(lastErrorLine(cls.err).find("scene.xyz: a class filter was requested"), std::string::npos) << cls.err;
}

}  // namespace
