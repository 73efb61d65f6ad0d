// torrt_fly on a mission planned with --map-offset: the map gets the plan's offset (from
// --map-offset, or from the plan.json beside the trajectory), so the flight is checked where it
// was planned; and a clearance that was not measured (the flight outside the known map) is null,
// never a number. The flown clearance is checked against brute force over the file's points.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

using P = torrt::test::ScenePoint;

torrt::test::CommandResult fly(const std::string& args) {
  return torrt::test::runCommand("'" TORRT_BINARY_DIR "/apps/torrt_fly' " + args);
}

TEST(FlyOffset, APlanMadeWithAMapOffsetIsFlownOverTheOffsetMap) {
  const std::string dir = torrt::test::tempDir("fly_offset");
  const std::vector<P> pts = torrt::test::pillarWallScene();
  const std::string map = dir + "/scene.xyz";
  std::ofstream(map) << torrt::test::sceneXyz(pts, 1.0, 4);
  // The scene stored with a local origin: RD New is the file's coordinates + 85000,447000,0.
  const auto plan = torrt::test::runCommand(torrt::test::torrtPlanCommand(
      "--map '" + map +
      "' --map-offset 85000,447000,0 --crs EPSG:28992 --map-kind full3d --safe-dist 1 "
      "--position-uncertainty 0.5 --acceptance-radius 0.5 --start 85005,447015,6 --goal 85055,447015,6 --ceiling 20 "
      "--quiet --out '" +
      dir + "/run'"));
  ASSERT_EQ(plan.code, 0) << plan.err;

  // No --map-offset: the plan.json beside the trajectory gives it.
  const auto f = fly("--trajectory '" + dir + "/run' --map '" + map + "' --map-kind full3d --safe-dist 1 --quiet");
  ASSERT_EQ(f.code, 0) << f.err;
  const json j = json::parse(torrt::test::slurp(dir + "/run/flight.json"));
  EXPECT_EQ(j.at("map").at("map_offset_from"), (fs::path(dir + "/run") / "plan.json").string());
  const double measured = j.at("clearance").at("min_clearance_m").get<double>();
  std::vector<P> flown = torrt::test::csvPoints(dir + "/run/flight.csv", 1);
  ASSERT_GE(flown.size(), 2u);
  for (P& p : flown) p.x -= 85000, p.y -= 447000;                               // back to the file's frame
  EXPECT_NEAR(measured, torrt::test::bruteSegmentClearance(flown, pts), 2e-3);  // flight.csv rounds positions
  EXPECT_GE(measured, 1.0);

  // The wrong offset (none): every flown sample is outside the known map; the clearance was not
  // measured, so it is null, not a number.
  const auto wrong = fly("--trajectory '" + dir + "/run' --map '" + map +
                         "' --map-offset 0,0,0 --map-kind full3d "
                         "--safe-dist 1 --quiet --out '" +
                         dir + "/wrong'");
  EXPECT_EQ(wrong.code, 9) << wrong.err;
  const json w = json::parse(torrt::test::slurp(dir + "/wrong/flight.json"));
  EXPECT_EQ(w.at("status"), "outside_known_map");
  EXPECT_TRUE(w.at("clearance").at("min_clearance_m").is_null()) << w.at("clearance").dump();
  EXPECT_TRUE(w.at("clearance").at("planned_min_clearance_m").is_null());
  EXPECT_TRUE(w.at("clearance").at("margin_violated").is_null());
  // --map-offset needs a map.
  const auto no_map = fly("--trajectory '" + dir + "/run' --map-offset 1,2,3 --quiet --out '" + dir + "/nomap'");
  EXPECT_EQ(no_map.code, 2);
  EXPECT_NE(no_map.err.find("--map-offset needs --map"), std::string::npos) << no_map.err;
}

// A flight over a hole of the map (a missing tile) is over unknown space: outside_known_map, the
// samples in the hole counted, and no clearance figure.
TEST(FlyOffset, AFlightOverAMissingTileIsOutsideTheKnownMap) {
  const std::string dir = torrt::test::tempDir("fly_hole");
  std::string three;  // an 80 m ground in 40 m quadrants, the north-east one missing
  char b[96];
  for (double x = 0; x <= 80; x += 0.5)
    for (double y = 0; y <= 80; y += 0.5)
      if (x < 40 || y < 40) {
        std::snprintf(b, sizeof b, "%.1f %.1f 0\n", x, y);
        three += b;
      }
  std::ofstream(dir + "/three.xyz") << three;
  std::ofstream(dir + "/trajectory.csv") << torrt::test::quinticTrajectoryCsv(20.0, {10, 10, 8}, {70, 70, 8});
  const auto f = fly("--trajectory '" + dir + "/trajectory.csv' --map '" + dir + "/three.xyz' --safe-dist 1 --quiet");
  EXPECT_EQ(f.code, 9) << f.err;
  const json j = json::parse(torrt::test::slurp(dir + "/flight.json"));
  EXPECT_EQ(j.at("status"), "outside_known_map");
  EXPECT_GT(j.at("clearance").at("samples_in_holes").get<int>(), 0);
  EXPECT_TRUE(j.at("clearance").at("min_clearance_m").is_null());
  EXPECT_NE(j.at("message").get<std::string>().find("or in its holes"), std::string::npos);
}

}  // namespace
