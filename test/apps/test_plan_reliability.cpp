// torrt_plan against hostile maps and options: cleaning never weakens the certificate, exports
// reload to the same map, one folder holds one run. Safety checks are brute force over the
// points the test wrote (support/oracle.hpp), never the code under test.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using torrt::MapKind;
using torrt::Path;
using torrt::Vec3;
using torrt::Vec3f;
using torrt::test::slurp;

namespace {

const std::string kFly = TORRT_BINARY_DIR "/apps/torrt_fly";

torrt::test::CommandResult plan(const std::string& args) {
  return torrt::test::runCommand(torrt::test::torrtPlanCommand(args));
}

void writeXyz(const std::string& file, const std::vector<Vec3f>& pts) {
  std::ofstream f(file);
  char buf[96];
  for (const auto& p : pts) {
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f\n", p.x(), p.y(), p.z());
    f << buf;
  }
}

/// The x, y, z columns of a torrt CSV (path.csv: the first three; trajectory.csv: 1..3).
Path csvPoints(const std::string& text, int first_column) {
  Path out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    out.emplace_back(v.at(first_column), v.at(first_column + 1), v.at(first_column + 2));
  }
  return out;
}

/// The number after "key": in a JSON text (first occurrence).
double jsonNumber(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\": ");
  if (p == std::string::npos) return std::nan("");
  return std::stod(json.substr(p + key.size() + 4));
}

/// A flat floor z = 0, [0, 40] x [0, 20] every 0.5 m.
std::vector<Vec3f> floorPoints() {
  std::vector<Vec3f> pts;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 40; ++j) pts.emplace_back(0.5f * i, 0.5f * j, 0.0f);
  return pts;
}

/// Plans from (2, 9.5, 10) to (38, 9.5, 10) on `pts` (full3d, S = 2) with `extra` flags and checks
/// path.csv, trajectory.csv and the reported clearances against every point written.
void expectCertifiedAgainstPointsAsRead(const std::vector<Vec3f>& pts, const std::string& extra) {
  const std::string dir = torrt::test::tempDir("clean");
  writeXyz(dir + "/m.xyz", pts);
  const auto r = plan("--map '" + dir +
                      "/m.xyz' --map-kind full3d --safe-dist 2 --min-density 0.01 --ceiling 14 --start 2,9.5,10 "
                      "--goal 38,9.5,10 --quiet " +
                      extra + " --out '" + dir + "/o'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = slurp(dir + "/o/plan.json");
  const Path path = csvPoints(slurp(dir + "/o/path.csv"), 0);
  const Path traj = csvPoints(slurp(dir + "/o/trajectory.csv"), 1);
  ASSERT_GE(path.size(), 2u);
  const double path_truth = torrt::test::bruteMinClearance(pts, MapKind::Full3d, path, 0.005);
  const double traj_truth = torrt::test::bruteMinClearance(pts, MapKind::Full3d, traj, 0.005);
  // path.csv rounds to 0.1 mm: allow that much.
  EXPECT_GE(path_truth, 2.0 - 2e-4) << extra;
  EXPECT_GE(traj_truth, 2.0 - 2e-4) << extra;
  EXPECT_NEAR(jsonNumber(json, "min_clearance_m"), path_truth, 2e-3) << extra;
  EXPECT_LE(jsonNumber(json, "trajectory_min_clearance_m"), traj_truth + 2e-3) << extra;
  EXPECT_LE(jsonNumber(json, "certificate_min_clearance_m"), traj_truth + 2e-3) << extra;
  EXPECT_NE(json.find("\"certificate\""), std::string::npos);
  if (extra.find("--voxel-size 2") != std::string::npos) {
    EXPECT_NEAR(jsonNumber(json, "inflation_m"), std::sqrt(3.0) * 2, 1e-3);
  }
}

}  // namespace

// Voxel downsampling keeps one centroid per voxel. Here each obstacle voxel holds one point at the
// corner facing the straight line and many at the far corner: the centroid is almost a diagonal
// (sqrt(3) v = 3.46 m) away from the near point, so a checker on the centroids alone with S = 2 m
// lets the straight line pass 0.5 m from it.
TEST(PlanCleaning, VoxelCornersDoNotWeakenTheCertificate) {
  std::vector<Vec3f> pts = floorPoints();
  for (int cell = 8; cell < 12; ++cell) {
    const float x0 = 2.0f * cell;
    pts.emplace_back(x0, 10.0f, 10.0f);
    for (int k = 0; k < 40; ++k) pts.emplace_back(x0 + 1.99f - 0.0005f * k, 11.99f - 0.0003f * k, 11.99f);
  }
  expectCertifiedAgainstPointsAsRead(pts, "--voxel-size 2");
}

// Statistical outlier removal drops an isolated point (a wire, a pole top): it still counts.
TEST(PlanCleaning, RemovedOutliersStayObstacles) {
  std::vector<Vec3f> pts = floorPoints();
  pts.emplace_back(20.0f, 10.0f, 10.0f);
  expectCertifiedAgainstPointsAsRead(pts, "--remove-outliers");
  expectCertifiedAgainstPointsAsRead(pts, "--remove-outliers --voxel-size 1");
}

// UTM-sized coordinates (the map gets an offset): the exported map is in the file's frame and
// reloads to the same points, whatever the case of its extension; flying against it reports what
// flying against the original does.
TEST(PlanExport, ExportedMapReloadsToTheSameMapInTheFileFrame) {
  const std::string dir = torrt::test::tempDir("export");
  std::vector<Vec3> pts;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 40; ++j)
      pts.emplace_back(480000.25 + 0.5 * i, 5426000.5 + 0.5 * j, 2.0 + ((i > 30 && i < 40 && j < 30) ? 6.0 : 0.0));
  {
    std::ofstream f(dir + "/utm.xyz");
    char buf[128];
    for (const auto& p : pts) {
      std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f\n", p.x(), p.y(), p.z());
      f << buf;
    }
  }
  const std::string q =
      "--map '" + dir + "/utm.xyz' --start 480005,5426010,9 --goal 480035,5426010,9 --ceiling 20 --quiet";
  ASSERT_EQ(plan(q + " --export-map M.PLY --out '" + dir + "/run'").code, 0);
  ASSERT_EQ(plan(q + " --export-map '" + dir + "/m.XYZ' --out '" + dir + "/run2'").code, 0);
  ASSERT_EQ(plan(q + " --export-map '" + dir + "/m.csv' --out '" + dir + "/run3'").code, 0);
  ASSERT_EQ(slurp(dir + "/run/M.PLY").rfind("ply\n", 0), 0u);
  const torrt::MapPtr original = torrt::loadMap(dir + "/utm.xyz");
  ASSERT_FALSE(original->offset().isZero());
  for (const std::string& file : {dir + "/run/M.PLY", dir + "/m.XYZ", dir + "/m.csv"}) {
    const torrt::MapPtr back = torrt::loadMap(file);
    ASSERT_EQ(back->size(), original->size()) << file;
    EXPECT_EQ(back->offset(), original->offset()) << file;
    for (std::size_t i = 0; i < original->size(); ++i)
      ASSERT_EQ(back->points()[i], original->points()[i]) << file << " point " << i;
  }
  // plan -> export -> fly: the clearance against the exported map is the one against the original.
  const std::string fly = "'" + kFly + "' --trajectory '" + dir + "/run' --quiet --map ";
  ASSERT_EQ(torrt::test::runCommand(fly + "'" + dir + "/utm.xyz' --out '" + dir + "/f1'").code, 0);
  ASSERT_EQ(torrt::test::runCommand(fly + "'" + dir + "/run/M.PLY' --out '" + dir + "/f2'").code, 0);
  const double c1 = jsonNumber(slurp(dir + "/f1/flight.json"), "min_clearance_m");
  const double c2 = jsonNumber(slurp(dir + "/f2/flight.json"), "min_clearance_m");
  EXPECT_GT(c1, 3.0);
  EXPECT_DOUBLE_EQ(c1, c2);
}

TEST(PlanExport, ExportNeverOverwritesAnOutputOrTheInput) {
  const std::string dir = torrt::test::tempDir("export");
  for (const char* name : {"plan.json", "path.csv", "trajectory.csv", "flight.csv", "scene.ply"}) {
    const auto r = plan("--preset 1 --quiet --export-map " + std::string(name) + " --out '" + dir + "/o'");
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_NE(r.err.find("--export-map"), std::string::npos) << r.err;
    const auto r2 = plan("--preset 1 --quiet --export-map '" + dir + "/o/" + name + "' --out '" + dir + "/o'");
    EXPECT_EQ(r2.code, 2) << name;
  }
  EXPECT_FALSE(fs::exists(dir + "/o"));
  writeXyz(dir + "/in.xyz", floorPoints());
  const auto r = plan("--map '" + dir + "/in.xyz' --analyze-only --quiet --min-density 0.01 --export-map '" + dir +
                      "/in.xyz' --out '" + dir + "/o'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is the input map"), std::string::npos) << r.err;
  EXPECT_EQ(plan("--preset 1 --quiet --export-map campus.obj --out '" + dir + "/o'").code, 2);
}

// One folder holds one run: a plan and the flights of its trajectory.
TEST(PlanOutputs, ANewRunRemovesTheStaleOutputsOfAnOtherRunOnly) {
  const std::string dir = torrt::test::tempDir("outs"), out = dir + "/o";
  auto has = [&](const char* name) { return fs::exists(out + "/" + name); };
  ASSERT_EQ(plan("--preset 1 --quiet --export-map campus.xyz --out '" + out + "'").code, 0);
  std::ofstream(out + "/notes.txt") << "mine\n";
  ASSERT_EQ(torrt::test::runCommand("'" + kFly + "' --trajectory '" + out + "' --quiet").code, 0);
  for (const char* f :
       {"flight.csv", "flight.json", "top_view.svg", "side_view.svg", "tracking_error.svg", "plan.json"})
    EXPECT_TRUE(has(f)) << f;
  // A second flight replaces the flight files only.
  ASSERT_EQ(torrt::test::runCommand("'" + kFly + "' --trajectory '" + out + "' --quiet --seed 2").code, 0);
  EXPECT_TRUE(has("plan.json"));
  EXPECT_TRUE(has("trajectory.csv"));
  // An analysis of the same map and analysis belongs to the plan: both stay.
  ASSERT_EQ(plan("--analyze-only --quiet --out '" + out + "'").code, 0);
  EXPECT_TRUE(has("plan.json"));
  EXPECT_TRUE(has("flight.json"));
  EXPECT_TRUE(has("analysis.json"));
  // A new plan: the older plan's flights go, the matching analysis stays.
  ASSERT_EQ(plan("--preset 2 --quiet --out '" + out + "'").code, 0);
  for (const char* f : {"flight.csv", "flight.json", "top_view.svg", "side_view.svg", "tracking_error.svg"})
    EXPECT_FALSE(has(f)) << f;
  EXPECT_TRUE(has("analysis.json"));
  EXPECT_TRUE(has("path.csv"));
  // An analysis of another map: the campus plan and analysis go.
  writeXyz(dir + "/floor.xyz", floorPoints());
  ASSERT_EQ(plan("--map '" + dir + "/floor.xyz' --analyze-only --quiet --min-density 0.01 --out '" + out + "'").code,
            0);
  for (const char* f : {"path.csv", "trajectory.csv", "plan.json", "scene.ply"}) EXPECT_FALSE(has(f)) << f;
  EXPECT_NE(slurp(out + "/analysis.json").find("floor.xyz"), std::string::npos);
  // ... and a plan of the campus removes that analysis.
  ASSERT_EQ(plan("--preset 1 --quiet --out '" + out + "'").code, 0);
  EXPECT_FALSE(has("analysis.json"));
  // Never a file torrt does not write, nor an exported map.
  EXPECT_EQ(slurp(out + "/notes.txt"), "mine\n");
  EXPECT_TRUE(has("campus.xyz"));
  // A failed run changes nothing.
  ASSERT_EQ(torrt::test::runCommand("'" + kFly + "' --trajectory '" + out + "' --quiet").code, 0);
  EXPECT_EQ(plan("--preset 1 --quiet --max-speed 0 --out '" + out + "'").code, 2);
  EXPECT_TRUE(has("flight.json"));
}

// Endpoints at or just above the C-space floor (ground + S on an airborne map): no certified
// segment can leave them, so they are refused with the floor named, never planned into an
// iteration limit or a runaway time allocation. A margin of S + minAdvance() plans, every seed.
TEST(PlanEndpoints, OnTheCSpaceFloorRefusedJustAbovePlanned) {
  const std::string dir = torrt::test::tempDir("floor");
  std::vector<Vec3f> pts;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 40; ++j) pts.emplace_back(0.5f * i, 0.5f * j, (i > 30 && i < 40 && j < 30) ? 8.0f : 0.0f);
  writeXyz(dir + "/block.xyz", pts);
  const std::string map = "--map '" + dir + "/block.xyz' --ceiling 20 --quiet --max-iterations 20000 ";
  // S = 3 m from the analysis: the floor is z = 3; minAdvance = 0.01 S = 0.03 m.
  for (const char* z : {"3", "3.001", "3.005", "3.029"}) {
    const auto r = plan(map + "--start 5,10," + z + " --goal 35,10,6 --out '" + dir + "/never'");
    EXPECT_EQ(r.code, 2) << z << ": " << r.err;
    EXPECT_NE(r.err.find("--start (5.000, 10.000, " + std::string(z)), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is on the C-space floor z = 3.000 m"), std::string::npos) << r.err;
    const auto g = plan(map + "--start 5,10,6 --goal 35,10," + z + " --out '" + dir + "/never'");
    EXPECT_EQ(g.code, 2) << z;
    EXPECT_NE(g.err.find("--goal"), std::string::npos) << g.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/never"));
  for (int seed = 1; seed <= 8; ++seed) {
    const std::string out = dir + "/s" + std::to_string(seed);
    const auto r =
        plan(map + "--start 5,10,3.031 --goal 35,10,3.031 --seed " + std::to_string(seed) + " --out '" + out + "'");
    ASSERT_EQ(r.code, 0) << "seed " << seed << ": " << r.err;
    const std::string json = slurp(out + "/plan.json");
    const double duration = jsonNumber(json, "duration_s");
    EXPECT_GT(duration, 30.0 / 5.0) << seed;  // at least the straight line at the speed limit
    EXPECT_LT(duration, 600.0) << seed;
    const Path traj = csvPoints(slurp(out + "/trajectory.csv"), 1);
    EXPECT_GE(torrt::test::bruteMinClearance(pts, MapKind::Airborne, traj, 0.01), 3.0 - 2e-4) << seed;
  }
}

// A decimal-comma CSV (a locale's export) read as commas-as-separators loses the roof and plans
// through it: it is refused instead.
TEST(PlanMapText, DecimalCommaCsvIsRefusedNotPlannedThrough) {
  const std::string dir = torrt::test::tempDir("dcomma");
  {
    std::ofstream f(dir + "/roof.csv");
    f << "x;y;z\n";
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j <= 40; ++j) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f;%.2f;%.2f\n", 0.5 * i, 0.5 * j, (i > 30 && i < 50) ? 12.0 : 0.0);
        std::string row = buf;
        for (char& c : row)
          if (c == '.') c = ',';
        f << row;
      }
  }
  const auto r =
      plan("--map '" + dir + "/roof.csv' --start 5,10,6 --goal 35,10,6 --ceiling 30 --quiet --out '" + dir + "/never'");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("roof.csv: line 2: '0,00;0,00;0,00' looks like decimal commas"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
}

namespace {
/// A binary float32 PLY of `pts` written little-endian, with the header saying `format`.
void writeFloatPly(const std::string& file, const std::vector<Vec3>& pts, const std::string& format) {
  std::ofstream f(file, std::ios::binary);
  f << "ply\nformat " << format << " 1.0\nelement vertex " << pts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : pts)
    for (int a = 0; a < 3; ++a) {
      const float v = static_cast<float>(p[a]);
      f.write(reinterpret_cast<const char*>(&v), 4);
    }
}
std::vector<Vec3> floorAt(double x0, double y0) {
  std::vector<Vec3> pts;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 40; ++j) pts.emplace_back(x0 + 0.5 * i, y0 + 0.5 * j, (i > 30 && i < 40) ? 8.0 : 0.0);
  return pts;
}
}  // namespace

// A big-endian header on little-endian data makes every coordinate a denormal: the 9e-41 m map is
// named implausible, not analysed as "extremely dense".
TEST(PlanMapPrecision, ImplausibleExtentIsANamedError) {
  const std::string dir = torrt::test::tempDir("prec");
  writeFloatPly(dir + "/swapped.ply", floorAt(0, 0), "binary_big_endian");
  const auto r = plan("--map '" + dir + "/swapped.ply' --analyze-only --quiet --out '" + dir + "/never'");
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("extent"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("implausible"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
  // The same bytes with the right header plan.
  writeFloatPly(dir + "/right.ply", floorAt(0, 0), "binary_little_endian");
  EXPECT_EQ(plan("--map '" + dir + "/right.ply' --analyze-only --quiet --out '" + dir + "/ok'").code, 0);
}

// float32 coordinates far from the origin are coarse: an error above S/4, a warning in plan.json
// above S/100 (float32 UTM northings, 0.5 m steps, still plan with S = 3 m).
TEST(PlanMapPrecision, LostFloatPrecisionIsNamed) {
  const std::string dir = torrt::test::tempDir("prec");
  writeFloatPly(dir + "/far.ply", floorAt(4.0e7, 4.0e7), "binary_little_endian");  // float32 steps of 4 m
  const auto r =
      plan("--map '" + dir + "/far.ply' --start 40000005,40000010,6 --goal 40000035,40000010,6 --quiet --out '" + dir +
           "/never'");
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("float32 coordinates are 4 m apart"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
  writeFloatPly(dir + "/utm.ply", floorAt(480000.0, 5426000.0), "binary_little_endian");  // steps of 0.5 m
  const auto ok = plan("--map '" + dir +
                       "/utm.ply' --start 480005,5426010,14 --goal 480035,5426010,14 --ceiling 30 "
                       "--quiet --out '" +
                       dir + "/o'");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const std::string json = slurp(dir + "/o/plan.json");
  EXPECT_NE(json.find("\"warnings\""), std::string::npos);
  EXPECT_NE(json.find("lost float precision: the file's float32 coordinates are 0.5 m apart"), std::string::npos);
  EXPECT_NEAR(jsonNumber(json, "float32_coordinate_step_m"), 0.5, 1e-12);
}

TEST(PlanMapPrecision, IsprsFloat32UtmMapsStillLoad) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string dir = torrt::test::tempDir("prec");
  for (const char* name : {"CSite1_red1-utm.pcd", "CSite3_orig-utm.pcd"}) {
    const auto r =
        plan("--map '" + torrt::test::dataFile(name) + "' --analyze-only --quiet --out '" + dir + "/" + name + "'");
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_NE(slurp(dir + "/" + name + "/analysis.json").find("lost float precision"), std::string::npos) << name;
  }
}

TEST(PlanConfig, HashInValuesBomAndWhereAValueCameFrom) {
  const std::string dir = torrt::test::tempDir("cfg");
  fs::create_directories(dir + "/run#1");
  writeXyz(dir + "/run#1/floor.xyz", floorPoints());
  // '#' inside a value is part of it; ' #' starts a comment; a UTF-8 BOM is skipped.
  std::ofstream(dir + "/a.yaml") << "\xEF\xBB\xBF# site\nmap: " << dir
                                 << "/run#1/floor.xyz   # the floor\nmin_density: 0.01\n";
  const auto r = plan("--config '" + dir + "/a.yaml' --analyze-only --quiet --out '" + dir + "/o'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir + "/o/analysis.json").find("run#1/floor.xyz"), std::string::npos);
  // A BOM before a bad key is shown as such, not as '???'.
  std::ofstream(dir + "/b.yaml") << "\xEF\xBB\xBF"
                                 << "stepsize: 3\n";
  const auto b = plan("--config '" + dir + "/b.yaml' --analyze-only --quiet");
  EXPECT_EQ(b.code, 3);
  EXPECT_NE(b.err.find("unknown key 'stepsize'"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find("???"), std::string::npos) << b.err;
  // An error about a path from the config says it came from there.
  std::ofstream(dir + "/c.yaml") << "seed: 2\nmap: relative/site.ply\n";
  const auto c = plan("--config '" + dir + "/c.yaml' --analyze-only --quiet");
  EXPECT_EQ(c.code, 3);
  EXPECT_NE(c.err.find("relative/site.ply: no such file (--map from config " + dir + "/c.yaml line 2"),
            std::string::npos)
      << c.err;
}

TEST(PlanOptions, MicroscopicLengthsAreTypos) {
  for (const char* flag : {"--step-size 1e-6", "--safe-dist 0.001", "--voxel-size 1e-9"}) {
    const auto r = plan(std::string("--preset 1 --quiet --out /nonexistent/never ") + flag);
    EXPECT_EQ(r.code, 2) << flag << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(flag).substr(0, std::string(flag).find(' ')) + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is below"), std::string::npos) << r.err;
  }
}

namespace {
/// The last line of stderr that torrt_plan wrote itself (PCL may print its own warnings first).
std::string torrtErrorLine(const torrt::test::CommandResult& r) {
  return torrt::test::lastErrorLine(r.err, "torrt_plan");
}
}  // namespace

TEST(PlanConfig, MalformedFilesAreFileErrorsNamingTheLine) {
  // docs/reliability.md: a line with no colon, a repeated key, a bad boolean and binary data in
  // --config FILE are file errors (exit 3) naming the file and line; nothing is written.
  const std::string dir = torrt::test::tempDir("cfg_bad");
  struct Case {
    std::string name, text, says;
  };
  const std::vector<Case> cases = {
      {"nocolon.yaml", "preset: 1\nseed 3\n", "nocolon.yaml: line 2: expected 'key: value', got 'seed 3'"},
      {"repeated.yaml", "preset: 1\nseed: 3\n# a comment\nseed: 4\n", "repeated.yaml: line 4: key 'seed' repeated"},
      {"bool.yaml", "preset: 1\nquiet: yes\n", "bool.yaml: line 2: quiet: 'yes' is not true/false"},
      {"binary.yaml", std::string("preset: 1\nseed: 3\nsm") + '\0' + "other: none\n",
       "binary.yaml: line 3: binary data"},
  };
  for (const Case& c : cases) {
    {
      std::ofstream f(dir + "/" + c.name, std::ios::binary);
      f.write(c.text.data(), static_cast<std::streamsize>(c.text.size()));
    }
    const std::string out = dir + "/out_" + c.name;
    const auto r = plan("--config '" + dir + "/" + c.name + "' --quiet --out '" + out + "'");
    EXPECT_EQ(r.code, 3) << c.name << "\n" << r.err;
    const std::string line = torrtErrorLine(r);
    EXPECT_NE(line.find(c.says), std::string::npos) << c.name << " said: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "no output may be written: " << c.name;
  }
  // The same keys, well formed, plan (the cases above fail for the reason named, not another).
  std::ofstream(dir + "/good.yaml") << "preset: 1\nseed: 3\nquiet: true\n";
  EXPECT_EQ(plan("--config '" + dir + "/good.yaml' --smoother none --out '" + dir + "/good'").code, 0);
}

TEST(PlanOptions, AFlagMissingItsValueIsAUsageError) {
  const std::string dir = torrt::test::tempDir("missing_value");
  for (const std::string flag : {"--seed", "--step-size", "--goal", "--max-speed"}) {
    const auto r = plan("--preset 1 --quiet --out '" + dir + "/o' " + flag);
    EXPECT_EQ(r.code, 2) << flag << "\n" << r.err;
    EXPECT_NE(torrtErrorLine(r).find(flag + " needs a value"), std::string::npos) << flag << " said: " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/o")) << flag;
  }
  // A value forgotten before another flag: that flag is named, not taken as the value.
  const auto r = plan("--preset 1 --seed --out '" + dir + "/o'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(torrtErrorLine(r).find("--seed needs a value N (got the flag --out)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/o"));
}

TEST(PlanMapText, AMapOfDuplicatesOnlyIsUnusable) {
  // Three copies of one point: one point is left after the duplicates are dropped, its surface
  // density is 0 and the analysis fails (exit 5), whether analysing only or planning.
  const std::string dir = torrt::test::tempDir("dups");
  writeXyz(dir + "/dups.xyz", {Vec3f(1, 2, 3), Vec3f(1, 2, 3), Vec3f(1, 2, 3)});
  for (const std::string mode : {"--analyze-only", "--start 1,2,8 --goal 1,2,9"}) {
    const auto r = plan("--map '" + dir + "/dups.xyz' " + mode + " --out '" + dir + "/o'");
    EXPECT_EQ(r.code, 5) << mode << "\n" << r.err;
    EXPECT_NE(r.err.find("is unusable: surface density 0.000 pts/m^2 is at or below the lower bound"),
              std::string::npos)
        << mode << " said: " << r.err;
    if (mode == "--analyze-only") {
      EXPECT_NE(r.out.find("1 points (0 non-finite, 2 duplicates dropped)"), std::string::npos) << r.out;
    }
    EXPECT_FALSE(fs::exists(dir + "/o/path.csv")) << mode;
    EXPECT_FALSE(fs::exists(dir + "/o/trajectory.csv")) << mode;
  }
}

TEST(PlanLimits, UnreachableSpeedLimitsAreNoResultAndWriteNothing) {
  // 1 mm/s over the ~140 m preset-1 trajectory needs ~38 h, past the 10 h cap: no trajectory,
  // exit 4 (no result) and no files; the path is found, so this is the smoother's refusal.
  const std::string dir = torrt::test::tempDir("limits");
  for (const std::string smoother : {"minsnap", "bspline"}) {
    const auto r = plan("--preset 1 --seed 1 --max-speed 0.001 --smoother " + smoother + " --quiet --out '" + dir +
                        "/" + smoother + "'");
    EXPECT_EQ(r.code, 4) << smoother << "\n" << r.err;
    EXPECT_NE(r.err.find("limits_unreachable"), std::string::npos) << smoother << " said: " << r.err;
    EXPECT_NE(r.err.find("max_duration_s 36000"), std::string::npos) << smoother << " said: " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/" + smoother)) << "no files may be written: " << smoother;
  }
  // Reachable limits on the same problem plan (the refusal is the limit's, not the problem's).
  EXPECT_EQ(plan("--preset 1 --seed 1 --max-speed 1 --quiet --out '" + dir + "/ok'").code, 0);
}
