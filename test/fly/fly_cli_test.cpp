// End-to-end tests of the torrt_fly binary: exit codes, one-line errors, outputs, determinism.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include "torrt/collision/checker_options.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

const std::string kFly = TORRT_BINARY_DIR "/apps/torrt_fly";
const char* kHeader = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps";

using RunResult = torrt::test::CommandResult;
using torrt::test::slurp;

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

RunResult fly(const std::string& args, const std::string& /*dir*/) {
  return torrt::test::runCommand("'" + kFly + "' " + args);
}

/// A smooth quintic from a to b over T seconds, sampled at `rate` Hz (the trajectory.csv format).
std::string quinticCsv(double T, const double a[3], const double b[3], double rate = 50.0) {
  return torrt::test::quinticTrajectoryCsv(T, {a[0], a[1], a[2]}, {b[0], b[1], b[2]}, rate, 0.3);
}

std::string goodTrajectory(const std::string& dir) {
  const double a[3] = {0, 0, 10}, b[3] = {30, 10, 12};
  const std::string path = dir + "/trajectory.csv";
  write(path, quinticCsv(8.0, a, b));
  return path;
}

std::string withoutTiming(const std::string& json) {
  const auto pos = json.find("\"timing\"");
  return pos == std::string::npos ? json : json.substr(0, pos);
}

TEST(FlyCli, HelpExitsZero) {
  const std::string dir = torrt::test::tempDir("fly_help");
  const RunResult r = fly("--help", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--trajectory"), std::string::npos);
  EXPECT_NE(r.out.find("--gust-intensity"), std::string::npos);
}

TEST(FlyCli, BadArgumentsExitTwo) {
  const std::string dir = torrt::test::tempDir("fly_args");
  const std::string traj = goodTrajectory(dir);
  EXPECT_EQ(fly("", dir).code, 2);
  EXPECT_EQ(fly("--trajectory '" + traj + "' --bogus", dir).code, 2);
  RunResult r = fly("--trajectory '" + traj + "' --wind 1,2", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--wind"), std::string::npos) << r.err;
  r = fly("--trajectory '" + traj + "' --rate -5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rate"), std::string::npos) << r.err;
  EXPECT_EQ(fly("--trajectory '" + traj + "' --gust-intensity -1", dir).code, 2);
  EXPECT_EQ(fly("--trajectory '" + traj + "' --integrator euler", dir).code, 2);
  EXPECT_EQ(fly("--trajectory '" + traj + "' --safe-dist 2", dir).code, 2);  // needs --map
  EXPECT_FALSE(fs::exists(dir + "/flight.json"));
}

TEST(FlyCli, NumberFlagsSayWhatIsWrongWithTheText) {
  // Hex and other text is no decimal number; inf, nan and 1e999 are numbers, but not finite ones.
  const std::string dir = torrt::test::tempDir("fly_numbers");
  const std::string traj = goodTrajectory(dir);
  const std::pair<const char*, const char*> cases[] = {
      {"0x10", "--battery-wh: '0x10' is not a decimal number"},
      {"12abc", "--battery-wh: '12abc' is not a decimal number"},
      {"1,5", "--battery-wh: '1,5' is not a decimal number"},
      {"inf", "--battery-wh: 'inf' is not a finite number"},
      {"nan", "--battery-wh: 'nan' is not a finite number"},
      {"1e999", "--battery-wh: '1e999' is not a finite number"},
  };
  for (const auto& [value, needle] : cases) {
    const RunResult r = fly("--trajectory '" + traj + "' --battery-wh '" + value + "' --out '" + dir + "/o'", dir);
    EXPECT_EQ(r.code, 2) << value << ": " << r.err;
    const std::string line = torrt::test::lastErrorLine(r.err, "torrt_fly");
    EXPECT_NE(line.find(needle), std::string::npos) << value << ": " << r.err;
    EXPECT_EQ(r.err.find("decimal number"), r.err.rfind("decimal number")) << r.err;  // said once, on one line
  }
  EXPECT_FALSE(fs::exists(dir + "/o/flight.json"));
  // A decimal value is read: the flight runs with that battery (16 Wh is plenty here).
  const RunResult ok = fly("--trajectory '" + traj + "' --battery-wh 16.0 --out '" + dir + "/ok'", dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}

struct BadFile {
  const char* name;
  std::string content;
  std::string expect1, expect2;  // substrings the one-line message must contain
};

TEST(FlyCli, MalformedTrajectoriesExitThreeWithOneLineErrorsAndNoOutput) {
  const std::string h = kHeader;
  const std::string row0 = "0,0,0,10,0,0,0,0,0,0,0,0\n";
  const std::vector<BadFile> cases{
      {"missing_column", "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2\n0,0,0,10,0,0,0,0,0\n", "line 1",
       "az_mps2"},
      {"nan_value", h + "\n" + row0 + "1,1,0,10,nan,0,0,0,0,0,0,0\n", "line 3, column vx_mps", "'nan'"},
      {"text_value", h + "\n" + row0 + "1,1,0,abc,0,0,0,0,0,0,0,0\n", "line 3, column z_m", "'abc'"},
      {"time_not_increasing", h + "\n" + row0 + "1,1,0,10,0,0,0,0,0,0,0,0\n1,2,0,10,0,0,0,0,0,0,0,0\n",
       "line 4, column t_s", "not greater"},
      {"short_row", h + "\n" + row0 + "1,1,0,10\n", "line 3", "fields"},
      {"header_only", h + "\n", "no data rows", "header_only"},
      {"empty", "", "empty", "empty"},
  };
  for (const auto& c : cases) {
    const std::string dir = torrt::test::tempDir(std::string("fly_bad_") + c.name);
    const std::string path = dir + "/" + c.name + ".csv";
    write(path, c.content);
    const RunResult r = fly("--trajectory '" + path + "' --out '" + dir + "/out'", dir);
    EXPECT_EQ(r.code, 3) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << c.name << ": " << r.err;  // names the file
    EXPECT_NE(r.err.find(c.expect1), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect2), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;  // one line
    EXPECT_FALSE(fs::exists(dir + "/out")) << c.name;                                       // no partial output
  }
  const std::string dir = torrt::test::tempDir("fly_missing");
  const RunResult r = fly("--trajectory '" + dir + "/nope.csv'", dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("nope.csv"), std::string::npos) << r.err;
}

TEST(FlyCli, FliesAndWritesEveryOutput) {
  const std::string dir = torrt::test::tempDir("fly_ok");
  goodTrajectory(dir);
  // A torrt_plan-style directory as input: outputs go beside trajectory.csv by default.
  const RunResult r = fly("--trajectory '" + dir + "' --quiet", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"flight.csv", "flight.json", "flight.html", "top_view.svg", "side_view.svg", "tracking_error.svg"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  // Without --map and without a plan.json beside the trajectory the page says it has no map.
  EXPECT_NE(slurp(dir + "/flight.html").find("none (no --map and no plan.json beside the trajectory)"),
            std::string::npos);
  EXPECT_EQ(slurp(dir + "/top_view.svg").find("map height"), std::string::npos);
  const std::string csv = slurp(dir + "/flight.csv");
  EXPECT_EQ(csv.rfind("t_s,x_m,y_m,z_m,xd_m,yd_m,zd_m,", 0), 0u);
  EXPECT_NE(csv.find("F_N,Mx_Nm,My_Nm,Mz_Nm,f0_N"), std::string::npos);
  const std::string json = slurp(dir + "/flight.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"rms_position_error_m\""), std::string::npos);
  EXPECT_NE(json.find("\"real_time_factor\""), std::string::npos);
  EXPECT_NE(json.find("\"seed\": 1"), std::string::npos);
  EXPECT_NE(slurp(dir + "/top_view.svg").find("<polyline"), std::string::npos);
  // 10 s at 100 Hz logging: 1001 rows + header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1002);
}

TEST(FlyCli, SameSeedGivesByteIdenticalOutputs) {
  const std::string dir = torrt::test::tempDir("fly_det");
  const std::string traj = goodTrajectory(dir);
  const std::string args = "--trajectory '" + traj + "' --out '" + dir +
                           "/out' --wind 3,-2,0 --gust-intensity 1.5 "
                           "--position-noise 0.01 --seed 9 --quiet";
  ASSERT_EQ(fly(args, dir).code, 0);
  const std::string csv1 = slurp(dir + "/out/flight.csv"), json1 = slurp(dir + "/out/flight.json");
  const std::string svg1 = slurp(dir + "/out/top_view.svg"), html1 = slurp(dir + "/out/flight.html");
  ASSERT_EQ(fly(args, dir).code, 0);
  EXPECT_EQ(html1, slurp(dir + "/out/flight.html"));
  EXPECT_EQ(csv1, slurp(dir + "/out/flight.csv"));
  EXPECT_EQ(withoutTiming(json1), withoutTiming(slurp(dir + "/out/flight.json")));
  EXPECT_EQ(svg1, slurp(dir + "/out/top_view.svg"));
  EXPECT_NE(json1.find("\"timing\""), std::string::npos);
  // Another seed: other gusts, another flight.
  ASSERT_EQ(fly("--trajectory '" + traj + "' --out '" + dir +
                    "/out2' --wind 3,-2,0 --gust-intensity 1.5 "
                    "--position-noise 0.01 --seed 10 --quiet",
                dir)
                .code,
            0);
  EXPECT_NE(csv1, slurp(dir + "/out2/flight.csv"));
}

TEST(FlyCli, WindAndGustsStillArrive) {
  const std::string dir = torrt::test::tempDir("fly_wind");
  const std::string traj = goodTrajectory(dir);
  const RunResult r = fly("--trajectory '" + traj + "' --wind 5,0,0 --gust-intensity 2 --seed 4", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("completed"), std::string::npos) << r.out;
}

TEST(FlyCli, ImpossibleTrajectoryExitsFourWithAStatus) {
  const std::string dir = torrt::test::tempDir("fly_div");
  const double a[3] = {0, 0, 10}, b[3] = {400, 0, 10};  // 400 m in 4 s: ~190 m/s peak
  write(dir + "/trajectory.csv", quinticCsv(4.0, a, b));
  const RunResult r = fly("--trajectory '" + dir + "' --quiet", dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir + "/flight.json").find("\"status\": \"diverged\""), std::string::npos);
}

std::string groundMap(const std::string& dir) {
  // A flat ground 80 m x 40 m sampled every metre, plus a 6 m tall block under the route.
  std::string s;
  char buf[128];
  for (int x = -10; x <= 70; ++x)
    for (int y = -15; y <= 25; ++y) {
      const bool block = x >= 14 && x <= 18 && y >= 2 && y <= 8;
      std::snprintf(buf, sizeof(buf), "%d %d %d\n", x, y, block ? 6 : 0);
      s += buf;
    }
  const std::string path = dir + "/ground.xyz";
  write(path, s);
  return path;
}

TEST(FlyCli, MapClearanceIsReportedAndACloseFlightCollides) {
  const std::string dir = torrt::test::tempDir("fly_map");
  const std::string map = groundMap(dir);
  const std::string traj = goodTrajectory(dir);  // z 10 -> 12: 4 m above the 6 m block
  RunResult r =
      fly("--trajectory '" + traj + "' --map '" + map + "' --safe-dist 2 --out '" + dir + "/hi' --quiet", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::string json = slurp(dir + "/hi/flight.json");
  EXPECT_NE(json.find("\"collided\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"min_clearance_m\""), std::string::npos);
  EXPECT_NE(json.find("\"safe_distance_m\": 2"), std::string::npos);
  // The same route 7 m lower flies through the block (airborne: solid below its top): inside the
  // body radius, collided, exit 8.
  const double a[3] = {0, 0, 3}, b[3] = {30, 10, 5};
  write(dir + "/low.csv", quinticCsv(8.0, a, b));
  r = fly("--trajectory '" + dir + "/low.csv' --map '" + map + "' --safe-dist 2 --out '" + dir + "/lo' --quiet", dir);
  EXPECT_EQ(r.code, 8) << r.err;
  EXPECT_NE(r.err.find("collided"), std::string::npos) << r.err;
  json = slurp(dir + "/lo/flight.json");
  EXPECT_NE(json.find("\"status\": \"collided\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"collided\": true"), std::string::npos);
  // 1 m over the ground, far from the block: closer than S = 2 m but clear of the 0.352 m body:
  // the margin is violated, nothing was hit (exit 7); the clearance is the exact 1 m, not 0.
  const double ga[3] = {30, 0, 1}, gb[3] = {50, 10, 1};
  write(dir + "/skim.csv", quinticCsv(8.0, ga, gb));
  r = fly("--trajectory '" + dir + "/skim.csv' --map '" + map + "' --safe-dist 2 --out '" + dir + "/sk' --quiet", dir);
  EXPECT_EQ(r.code, 7) << r.err;
  json = slurp(dir + "/sk/flight.json");
  EXPECT_NE(json.find("\"status\": \"margin_violated\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"collided\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"planned_min_clearance_m\": 1,"), std::string::npos) << json;  // exactly 1 m
  // Beyond the scanned footprint (x > 70 m) nothing is known: outside_known_map, exit 9.
  const double oa[3] = {60, 0, 10}, ob[3] = {90, 0, 10};
  write(dir + "/out.csv", quinticCsv(8.0, oa, ob));
  r = fly("--trajectory '" + dir + "/out.csv' --map '" + map + "' --safe-dist 2 --out '" + dir + "/ou' --quiet", dir);
  EXPECT_EQ(r.code, 9) << r.err;
  EXPECT_NE(slurp(dir + "/ou/flight.json").find("\"status\": \"outside_known_map\""), std::string::npos);
  // A battery too small for the flight: battery_exhausted, exit 10.
  r = fly(
      "--trajectory '" + traj + "' --map '" + map + "' --safe-dist 2 --battery-wh 0.01 --out '" + dir + "/bat' --quiet",
      dir);
  EXPECT_EQ(r.code, 10) << r.err;
  EXPECT_NE(slurp(dir + "/bat/flight.json").find("\"battery_exhausted\""), std::string::npos);
  // A broken map file is a file error.
  write(dir + "/broken.xyz", "1 2\n");
  r = fly("--trajectory '" + traj + "' --map '" + dir + "/broken.xyz' --out '" + dir + "/br'", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/br"));
}

TEST(FlyCli, AnUnusableMapExitsFiveLikeTorrtPlan) {
  // A 4 m grid (0.06 pts/m^2) is below the density bound: the clearance report cannot be made.
  // torrt_fly exited 3 (file error) here; the map is readable, just unusable: 5, as torrt_plan.
  const std::string dir = torrt::test::tempDir("fly_sparse");
  {
    std::ofstream sparse(dir + "/sparse.xyz");
    for (int i = 0; i < 50; ++i)
      for (int j = 0; j < 50; ++j) sparse << i * 4 << " " << j * 4 << " 0\n";
  }
  const std::string traj = goodTrajectory(dir);
  const RunResult r = fly("--trajectory '" + traj + "' --map '" + dir + "/sparse.xyz' --out '" + dir + "/never'", dir);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("unusable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lower bound"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
}

TEST(FlyCli, PlanSmoothFlyOnARealUtmMapKeepsTheClearance) {
  // The whole pipeline through the library (plan, min-snap) and the binary (fly) on a real scan
  // in absolute UTM coordinates: the file-frame trajectory must line up with the map.
  TORRT_REQUIRE_REAL_MAPS();
  const std::string map_path = torrt::test::dataFile("CSite1_red1-utm.pcd");
  TORRT_REQUIRE_DATA_FILE("CSite1_red1-utm.pcd");
  using namespace torrt;
  const MapPtr map = loadMap(map_path);
  AnalysisOptions ao;
  const MapAnalysis an = analyzeMap(*map, ao);
  ASSERT_TRUE(an.ok) << an.failure;
  const CheckerPtr checker = makeKdTreeChecker(map, checkerOptions(an));
  const Aabb& b = an.cspace;
  const Vec3 range = b.max_m - b.min_m;
  const Vec3 start = b.min_m + Vec3(0.15 * range.x(), 0.2 * range.y(), 0.7 * range.z());
  const Vec3 goal = b.min_m + Vec3(0.45 * range.x(), 0.5 * range.y(), 0.85 * range.z());
  ASSERT_TRUE(checker->isFree(start) && checker->isFree(goal));
  RrtOptions ro;
  ro.step_size_m = an.step_size_m;
  TargetRrt planner(checker, ro);
  const PlanResult plan = planner.solve(start, goal);
  ASSERT_TRUE(plan.solved()) << plan.message;
  const SmoothingResult sm = smoothPath(plan.path, *checker, SmoothingOptions{});
  ASSERT_FALSE(sm.trajectory.empty()) << sm.message;
  const std::string dir = torrt::test::tempDir("fly_utm");
  write(dir + "/trajectory.csv", trajectoryCsv(sm.trajectory, 100.0, map->offset()));
  const RunResult r =
      fly("--trajectory '" + dir + "' --map '" + map_path + "' --wind 3,2,0 --gust-intensity 1 --quiet", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = slurp(dir + "/flight.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"collided\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"margin_violated\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"samples_outside_map\": 0"), std::string::npos) << json;
}

TEST(FlyCli, ReadmePlanThenFlyChain) {
  // README: torrt_plan writes DIR/trajectory.csv (and the embedded map on request); torrt_fly
  // flies it and checks the flown path against the same map and safe distance.
  const std::string plan = TORRT_BINARY_DIR "/apps/torrt_plan";
  if (!fs::exists(plan)) GTEST_SKIP() << plan << " not built";
  const std::string dir = torrt::test::tempDir("fly_chain");
  const std::string cmd = "'" + plan + "' --max-time 600 --preset 1 --export-map campus.ply --out '" + dir +
                          "/run' --quiet >'" + dir + "/plan.txt' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir + "/plan.txt");
  ASSERT_TRUE(fs::exists(dir + "/run/trajectory.csv"));
  const RunResult r = fly("--trajectory '" + dir + "/run' --map '" + dir + "/run/campus.ply' --quiet", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = slurp(dir + "/run/flight.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"collided\": false"), std::string::npos) << json;
  // With --map the plots and the page show the map.
  EXPECT_NE(slurp(dir + "/run/top_view.svg").find("map height [m]"), std::string::npos);
  EXPECT_NE(slurp(dir + "/run/side_view.svg").find("highest point within S"), std::string::npos);
  const std::string page = slurp(dir + "/run/flight.html");
  EXPECT_NE(page.find("\"total\": 352663"), std::string::npos) << "flight.html without the campus map";
  EXPECT_NE(page.find("\"flown min clearance\""), std::string::npos);
  // Without --map: the plan folder's map (the embedded campus, from plan.json) in the page and
  // the plots, for display only; flight.json has no clearance report.
  const RunResult bare = fly("--trajectory '" + dir + "/run' --out '" + dir + "/bare' --quiet", dir);
  ASSERT_EQ(bare.code, 0) << bare.err;
  const std::string bare_page = slurp(dir + "/bare/flight.html");
  EXPECT_NE(bare_page.find("\"total\": 352663"), std::string::npos) << "flight.html without the plan's map";
  EXPECT_NE(bare_page.find("embedded:campus, from "), std::string::npos);
  EXPECT_NE(bare_page.find("display only"), std::string::npos);
  EXPECT_EQ(bare_page.find("flown min clearance"), std::string::npos);
  EXPECT_NE(slurp(dir + "/bare/side_view.svg").find("highest point within S"), std::string::npos);
  EXPECT_NE(slurp(dir + "/bare/flight.json").find("\"clearance\": null"), std::string::npos);
}

}  // namespace
