// torrt_plan end to end: outputs, determinism, and every documented exit code.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

using CliRun = torrt::test::CommandResult;
using torrt::test::slurp;

CliRun plan(const std::string& args) { return torrt::test::runCommand(torrt::test::torrtPlanCommand(args)); }

std::string withoutTiming(const std::string& json) {
  const auto p = json.find("\"timing\"");
  return p == std::string::npos ? json : json.substr(0, p);
}

/// The last line of stderr that torrt wrote (PCL may print its own warnings first).
std::string errorLine(const CliRun& r) { return torrt::test::lastErrorLine(r.err, "torrt_plan"); }

}  // namespace

TEST(PlanCli, PresetWritesAllOutputs) {
  const std::string dir = torrt::test::tempDir("cli") + "/out";
  const CliRun r = plan("--preset 1 --seed 3 --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir + "/path.csv");
  EXPECT_EQ(csv.rfind("x_m,y_m,z_m\n230.0000,120.0000,45.0000\n", 0), 0u) << csv.substr(0, 80);
  EXPECT_NE(csv.find("150.0000,30.0000,15.0000\n"), std::string::npos);
  const std::string json = slurp(dir + "/plan.json");
  for (const char* key : {"\"status\": \"solved\"", "\"seed\": 3", "\"planning_time_s\"", "\"path_length_m\"",
                          "\"min_clearance_m\"", "\"collision_queries\"", "\"tree_size\"", "\"density_class\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_EQ(slurp(dir + "/scene.ply").rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const std::string page = slurp(dir + "/scene.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* key :
       {"\"total\": 352663", "\"RRT path length\"", "\"safe distance S\"", "\"name\": \"trajectory\""})
    EXPECT_NE(page.find(key), std::string::npos) << key;
  EXPECT_EQ(slurp(dir + "/trajectory.csv")
                .rfind("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps\n", 0),
            0u);
  EXPECT_NE(json.find("\"smoothing_status\": \"ok\""), std::string::npos);
  EXPECT_NE(r.out.find("solved"), std::string::npos);
}

TEST(PlanCli, SameSeedSameBytes) {
  const std::string a = torrt::test::tempDir("cli") + "/a", b = torrt::test::tempDir("cli") + "/b";
  ASSERT_EQ(plan("--preset 2 --seed 9 --quiet --out '" + a + "'").code, 0);
  fs::rename(a, b);  // the same --out both times: it is echoed into plan.json
  ASSERT_EQ(plan("--preset 2 --seed 9 --quiet --out '" + a + "'").code, 0);
  EXPECT_EQ(slurp(a + "/path.csv"), slurp(b + "/path.csv"));
  EXPECT_EQ(slurp(a + "/scene.ply"), slurp(b + "/scene.ply"));
  EXPECT_EQ(slurp(a + "/scene.html"), slurp(b + "/scene.html"));
  EXPECT_EQ(slurp(a + "/trajectory.csv"), slurp(b + "/trajectory.csv"));
  EXPECT_EQ(withoutTiming(slurp(a + "/plan.json")), withoutTiming(slurp(b + "/plan.json")));
  EXPECT_NE(slurp(a + "/plan.json").find("\"timing\""), std::string::npos);
}

TEST(PlanCli, AnalyzeOnly) {
  const std::string dir = torrt::test::tempDir("cli") + "/an";
  const CliRun r = plan("--analyze-only --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir + "/analysis.json").find("\"surface_density_ptsm2\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/path.csv"));
  EXPECT_NE(r.out.find("StepSize 5.000 m, safe distance 3.000 m"), std::string::npos) << r.out;
}

TEST(PlanCli, OwnXyzFileAndConfig) {
  const std::string dir = torrt::test::tempDir("cli");
  {
    std::ofstream f(dir + "/ground.xyz");
    f << "x,y,z\n";
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; j <= 100; ++j)
        f << i * 0.5 << "," << j * 0.5 << "," << ((i > 40 && i < 60 && j < 80) ? 8 : 0) << "\n";
  }
  {
    std::ofstream c(dir + "/cfg.yaml");
    c << "# a config\nmap: " << dir
      << "/ground.xyz\nstart: 5,25,5\ngoal: 45,25,5\nsafe_dist: 2.0\nceiling: 12\nseed: 4\n";
  }
  const CliRun r = plan("--config '" + dir + "/cfg.yaml' --out '" + dir + "/o'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir + "/o/plan.json").find("\"safe_distance_m\": 2"), std::string::npos);
  std::ofstream(dir + "/bad.yaml") << "stepsize: 3\n";
  const CliRun bad = plan("--config '" + dir + "/bad.yaml'");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(errorLine(bad).find("unknown key 'stepsize'"), std::string::npos) << bad.err;
}

TEST(PlanCli, ExitCodesAndOneLineErrors) {
  const std::string dir = torrt::test::tempDir("cli");
  const std::string out = dir + "/never";
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  std::ofstream(dir + "/trunc.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                       "property float y\nproperty float z\nend_header\nabc";
  {
    std::ofstream sparse(dir + "/sparse.xyz");
    for (int i = 0; i < 50; ++i)
      for (int j = 0; j < 50; ++j) sparse << i * 4 << " " << j * 4 << " 0\n";  // 0.06 pts/m^2
  }
  const std::vector<Case> cases = {
      {"--bogus", 2, "unknown flag '--bogus'"},
      {"--preset 7", 2, "--preset"},
      {"--start 1,2", 2, "--start"},
      {"--start 230,120,45 --goal 150,30,nan", 2, "--goal"},
      {"--preset 1 --goal-bias 1.5", 2, "goal_bias"},
      {"--preset 1 --step-size -2", 2, "step_size_m"},
      {"--preset 1 --safe-ratio 0.9", 2, "safe_ratio"},
      {"--preset 1 --map-kind indoor", 2, "indoor"},
      {"--start 230,120,45 --goal 230,120,45", 2, "same point"},
      {"--start 190,80,20 --goal 150,30,15", 2, "--start (190.000, 80.000, 20.000) is under the sampled surface"},
      {"--start 230,120,45 --goal 150,30,900", 2, "outside the C-space"},
      {"--map '" + dir + "/missing.ply' --start 1,1,1 --goal 2,2,2", 3, "missing.ply: no such file"},
      {"--map '" + dir + "/trunc.ply' --start 1,1,1 --goal 2,2,2", 3, "truncated"},
      // A directory is read as tiles: the first bad one is named.
      {"--map '" + dir + "' --start 1,1,1 --goal 2,2,2", 3, "trunc.ply: truncated"},
      {"--map '" + dir + "/sparse.xyz' --start 1,1,5 --goal 100,100,5", 5, "lower bound"},
      {"--preset 2 --max-iterations 3 --goal-bias 0", 4, "no path"},
      {"--preset 1 --max-speed 0", 2, "max_speed"},
      {"--preset 1 --max-accel -1", 2, "max_accel"},
      {"--preset 1 --smoother spline", 2, "spline"},
      {"--preset 1 --max-speed 1e9", 2, "above 100 m/s"},
      {"--preset 1 --sample-rate 1e9", 2, "10000"},
      {"--preset 1 --step-size 1e6", 2, "larger than the map"},
      {"--preset 1 --ceiling 1e9", 2, "--ceiling"},
      {"--preset 1 --ceiling -50", 5, "ceiling"},
      {"--preset 1 --seed -1", 2, "--seed"},
      {"--preset 1 --random-steps 1e9", 2, "--random-steps"},
      {"--preset 1 --algorithm fast", 2, "--algorithm: 'fast'"},
      {"--preset 1 --algorithm paper --bidirectional", 2, "--bidirectional: contradicts"},
      {"--preset 1 --optimize-time -1", 2, "--optimize-time"},
      {"--preset 1 --bounds 0,0,0,10,10", 2, "--bounds"},
      {"--preset 1 --bounds 0,0,10,100,100,5", 2, "--bounds"},
      {"--preset 1 --bounds -100,0,0,100,100,100", 2, "scanned footprint"},
      {"--start 230,120,45 --goal 150,30,900", 2, "--bounds (or --ceiling) sets the box"},
  };
  for (const auto& c : cases) {
    const CliRun r = plan(c.args + " --out '" + out + "'");
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    const std::string line = errorLine(r);
    EXPECT_NE(line.find(c.says), std::string::npos) << c.args << " said: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "no output may be left behind: " << c.args;
  }
  EXPECT_EQ(plan("--help").code, 0);
}

TEST(PlanCli, AlgorithmBoundsAndOptimizationAreRecorded) {
  const std::string dir = torrt::test::tempDir("cli_alg");
  // The paper's algorithm, a box inside the campus footprint with a high top, 3 restarts.
  const CliRun r = plan(
      "--preset 1 --algorithm paper --bounds 5,5,0,265,265,120 --optimize-time 60 --optimize-rounds 3 "
      "--quiet --out '" +
      dir + "/a'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = slurp(dir + "/a/plan.json");
  EXPECT_NE(j.find("\"name\": \"paper\""), std::string::npos) << j.substr(0, 2000);
  EXPECT_NE(j.find("Algorithms 1-2 as stated"), std::string::npos);
  EXPECT_NE(j.find("\"optimization\""), std::string::npos);
  EXPECT_NE(j.find("\"rounds\": 3"), std::string::npos);
  EXPECT_NE(j.find("\"final_path_found_s\""), std::string::npos);
  {  // the box is the C-space's horizontal extent and top (without --bounds the top is ~61 m)
    const nlohmann::json doc = nlohmann::json::parse(j);
    const auto& cs = doc.at("analysis").at("cspace");
    EXPECT_EQ(cs.at("max_m").at(2).get<double>(), 120.0) << cs.dump();
    EXPECT_EQ(cs.at("max_m").at(0).get<double>(), 265.0) << cs.dump();
    EXPECT_EQ(cs.at("max_m").at(1).get<double>(), 265.0) << cs.dump();
    EXPECT_EQ(cs.at("min_m").at(0).get<double>(), 5.0) << cs.dump();
    EXPECT_EQ(cs.at("min_m").at(1).get<double>(), 5.0) << cs.dump();
  }
  // The round cap ends the run: the same bytes again.
  const CliRun r2 = plan(
      "--preset 1 --algorithm paper --bounds 5,5,0,265,265,120 --optimize-time 60 --optimize-rounds 3 "
      "--quiet --out '" +
      dir + "/b'");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(slurp(dir + "/a/path.csv"), slurp(dir + "/b/path.csv"));
  EXPECT_EQ(slurp(dir + "/a/trajectory.csv"), slurp(dir + "/b/trajectory.csv"));
  std::string jb = withoutTiming(slurp(dir + "/b/plan.json"));
  const auto at = jb.find(dir + "/b");  // the --out echo is the only difference
  ASSERT_NE(at, std::string::npos);
  jb.replace(at, dir.size() + 2, dir + "/a");
  EXPECT_EQ(withoutTiming(j), jb);
  // The default records the automatic mode.
  const CliRun d = plan("--preset 1 --quiet --out '" + dir + "/d'");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(slurp(dir + "/d/plan.json").find("\"name\": \"auto\""), std::string::npos);
}

TEST(PlanCli, RealMapInUtmCoordinates) {
  TORRT_REQUIRE_REAL_MAPS();
  // ISPRS Stuttgart: absolute UTM coordinates in, UTM coordinates out.
  const std::string dir = torrt::test::tempDir("cli") + "/utm";
  const CliRun r = plan("--map '" + torrt::test::dataFile("CSite3_orig-utm.pcd") +
                        "' --start 512100,5403200,350 --goal 512450,5403400,350 --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir + "/path.csv");
  EXPECT_EQ(csv.rfind("x_m,y_m,z_m\n512100.0000,5403200.0000,350.0000\n", 0), 0u) << csv.substr(0, 100);
}
