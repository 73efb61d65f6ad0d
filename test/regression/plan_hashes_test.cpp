// Pins the bytes of what torrt_plan writes: path.csv and trajectory.csv of a fixed set of runs on
// the real maps (every smoother, one tree and two) and on the embedded campus, and the campus
// points themselves. A change that alters a plan fails here; when that is intended, re-baseline
// on purpose (the commit says why):
//   TORRT_REBASELINE=1 build/test/test_regression --gtest_filter='PlanHashes.*'
// prints the new table for plan_hashes.txt.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"

#include "torrt/map/scene_generator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

struct PlanRun {
  std::string name;
  std::string map_file;  // the real map it needs (a file in the data folder), "" for the campus
  std::string args;
};

std::vector<PlanRun> runs() {
  const std::string m = torrt::test::dataDir();
  const std::string ahn3 = "--map '" + m + "/ahn3_delft_merged.ply' --step-size 5 --safe-dist 3 ";
  const std::string to = "--map '" + m + "/TO_core_last_zoom.ply' --step-size 5 --safe-dist 3 ";
  return {
      {"ahn3_minsnap", "ahn3_delft_merged.ply",
       ahn3 + "--start 190.8,91.3,12.89 --goal 78.8,224.3,7.89 --ceiling 13.394 --seed 5"},
      {"ahn3_bi_bspline", "ahn3_delft_merged.ply",
       ahn3 + "--start 157.350,87.118,7.327 --goal 3.999,135.013,12.408 --ceiling 13.6 --bidirectional "
              "--smoother bspline --seed 2"},
      {"ahn3_shortcut", "ahn3_delft_merged.ply",
       ahn3 + "--start 190.8,91.3,12.89 --goal 3.999,135.013,12.408 --smoother shortcut --seed 3"},
      {"toronto_minsnap", "TO_core_last_zoom.ply", to + "--start 20,20,70 --goal 230,230,60 --seed 1"},
      {"toronto_bi", "TO_core_last_zoom.ply",
       to + "--start 15,120,75 --goal 240,130,65 --ceiling 90 --bidirectional --seed 4"},
      {"preset1", "", "--preset 1 --seed 1"},
      {"preset3_bspline", "", "--preset 3 --seed 2 --smoother bspline"},
  };
}

/// name -> "path_hash trajectory_hash", from the pinned table beside this file.
std::map<std::string, std::string> pinned() {
  std::ifstream in(TORRT_SOURCE_DIR "/test/regression/plan_hashes.txt");
  std::map<std::string, std::string> t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string name, a, b;
    ss >> name >> a >> b;
    t[name] = a + " " + b;
  }
  return t;
}

bool rebaseline() { return std::getenv("TORRT_REBASELINE") != nullptr; }

}  // namespace

TEST(PlanHashes, PathAndTrajectoryBytesArePinned) {
  const auto table = pinned();
  if (!rebaseline()) {
    ASSERT_FALSE(table.empty()) << "test/regression/plan_hashes.txt is missing or empty";
  }
  // A run whose map is missing is skipped, and the test with it (so ctest shows it skipped, not
  // passed); under TORRT_REQUIRE_DATA=1 (CI) each such run is a failure naming the file.
  std::string missing;
  std::size_t checked = 0, runnable = 0;
  const std::vector<PlanRun> all = runs();
  for (const PlanRun& r : all) {
    if (!r.map_file.empty()) {
      const std::string why = torrt::test::missingData(r.map_file);
      if (!why.empty()) {
        if (torrt::test::dataRequired()) {
          ADD_FAILURE() << r.name << ": " << why << " (TORRT_REQUIRE_DATA is set: no skipping)";
        }
        missing += "\n  " + r.name + ": " + why;
        continue;
      }
    }
    ++runnable;
    const std::string dir = torrt::test::tempDir("hashes") + "/" + r.name;
    const auto res = torrt::test::runCommand(torrt::test::torrtPlanCommand("--quiet --out '" + dir + "' " + r.args));
    ASSERT_EQ(res.code, 0) << r.name << ": " << res.err;
    const std::string path = torrt::test::slurp(dir + "/path.csv"), traj = torrt::test::slurp(dir + "/trajectory.csv");
    ASSERT_FALSE(path.empty()) << r.name;
    ASSERT_FALSE(traj.empty()) << r.name;
    const std::string got = hex(fnv1a(path.data(), path.size())) + " " + hex(fnv1a(traj.data(), traj.size()));
    ++checked;
    if (rebaseline()) {
      std::printf("%s %s\n", r.name.c_str(), got.c_str());
      continue;
    }
    const auto it = table.find(r.name);
    ASSERT_NE(it, table.end()) << r.name << " is not in plan_hashes.txt; its hashes: " << got;
    EXPECT_EQ(got, it->second) << r.name << ": path.csv / trajectory.csv changed (args: " << r.args << ")";
  }
  EXPECT_EQ(checked, runnable);
  if (!missing.empty() && !torrt::test::dataRequired()) {
    GTEST_SKIP() << checked << " of " << all.size() << " pinned runs checked; skipped:" << missing;
  }
}

TEST(PlanHashes, CampusPointsArePinned) {
  // The embedded map is generated in code: the same points under every compiler and library.
  const std::vector<torrt::Vec3f> pts = torrt::generateCampus();
  ASSERT_FALSE(pts.empty());
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& p : pts) {
    const float c[3] = {p.x(), p.y(), p.z()};
    h = fnv1a(c, sizeof c, h);
  }
  const auto table = pinned();
  const auto it = table.find("campus_points");
  if (rebaseline()) {
    std::printf("campus_points %s %zu\n", hex(h).c_str(), pts.size());
    return;
  }
  ASSERT_NE(it, table.end());
  EXPECT_EQ(hex(h) + " " + std::to_string(pts.size()), it->second);
}

TEST(PlanHashes, TopSeedIsWrittenAsItIs) {
  // Seeds >= 2^63 once came out negative in plan.json.
  const std::string dir = torrt::test::tempDir("hashes") + "/seed";
  const auto res = torrt::test::runCommand("'" TORRT_BINARY_DIR
                                           "/apps/torrt_plan' --max-time 600 --preset 1 --smoother none --quiet "
                                           "--seed 18446744073709551615 --out '" +
                                           dir + "'");
  ASSERT_EQ(res.code, 0) << res.err;
  const std::string json = torrt::test::slurp(dir + "/plan.json");
  EXPECT_NE(json.find("\"seed\": 18446744073709551615,"), std::string::npos);
  EXPECT_EQ(json.find("\"seed\": -"), std::string::npos);
}

namespace {
double jsonNumber(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\": ");
  if (p == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + p + key.size() + 4, nullptr);
}
torrt::Path readPathCsv(const std::string& text) {
  torrt::Path path;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &z) == 3) path.emplace_back(x, y, z);
  }
  return path;
}
}  // namespace

TEST(PlanHashes, ReportedClearanceIsTheTruth) {
  // plan.json's min_clearance_m is the exact distance of path.csv from the campus under the
  // airborne rule: at most the brute-force minimum over 5 mm samples, and at least that less
  // half the spacing (the distance is 1-Lipschitz along the path); path.csv rounds to 0.1 mm,
  // which moves a distance by at most sqrt(3) x 0.05 mm.
  const std::string dir = torrt::test::tempDir("hashes") + "/truth";
  const auto res = torrt::test::runCommand(
      "'" TORRT_BINARY_DIR "/apps/torrt_plan' --max-time 600 --preset 2 --seed 4 --quiet --out '" + dir + "'");
  ASSERT_EQ(res.code, 0) << res.err;
  const std::string json = torrt::test::slurp(dir + "/plan.json");
  const double reported = jsonNumber(json, "min_clearance_m");
  const double safe = jsonNumber(json, "safe_distance_m");
  ASSERT_TRUE(std::isfinite(reported)) << json.substr(0, 400);
  const torrt::Path path = readPathCsv(torrt::test::slurp(dir + "/path.csv"));
  ASSERT_GE(path.size(), 2u);
  const auto map = torrt::test::campusMap();
  torrt::Path local;
  for (const auto& p : path) local.push_back(map->toLocal(p));
  const double spacing = 0.005;
  const double brute = torrt::test::bruteMinClearance(map->points(), torrt::MapKind::Airborne, local, spacing, 20.0);
  const double csv = 1e-4;
  EXPECT_LE(reported, brute + csv);
  EXPECT_GE(reported, brute - 0.5 * spacing - csv);
  EXPECT_GE(reported, safe);  // and it keeps the safe distance it reports
}
