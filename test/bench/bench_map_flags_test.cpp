// torrt_bench's survey map flags (common/map_flags): tiles give the merged file's query sets,
// --units scales a map in feet, --crop keeps every query inside the crop's planning box, and
// the flags' one-line errors (no --crop-margin: the queries have no corridor).
#include "support/data.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kBench = TORRT_BINARY_DIR "/apps/torrt_bench";
using torrt::test::slurp;

torrt::test::CommandResult bench(const std::string& args) {
  return torrt::test::runCommand("'" + kBench + "' " + args);
}

/// A 240 x 60 m ground every metre and a 12 m wall across x = 120 with a gap at y in [25, 37],
/// as one file and as two tiles split at x = 120, in `metres_per_unit` units.
void writeMaps(const std::string& dir, double metres_per_unit = 1.0, const std::string& stem = "wall") {
  std::ofstream whole(dir + "/" + stem + ".xyz"), west(dir + "/" + stem + "_w.xyz"), east(dir + "/" + stem + "_e.xyz");
  char b[96];
  auto put = [&](int x, int y, int z) {
    std::snprintf(b, sizeof b, "%.6f %.6f %.6f\n", x / metres_per_unit, y / metres_per_unit, z / metres_per_unit);
    whole << b;
    (x < 120 ? west : east) << b;
  };
  for (int x = 0; x <= 240; ++x)
    for (int y = 0; y <= 60; ++y) put(x, y, 0);
  for (int y = 0; y <= 60; ++y) {
    if (y >= 25 && y <= 37) continue;
    for (int z = 1; z <= 12; ++z) put(120, y, z);
  }
}

std::string lastErrorLine(const std::string& err) {
  std::istringstream in(err);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("torrt_bench:", 0) == 0) last = line;
  return last;
}

const std::string kRun = " --queries 10 --set low --ceiling-above-ground 10 --max-time 0.5 --planners torrt --quiet";

}  // namespace

TEST(BenchMapFlags, TilesAndFeetGiveTheMergedMetreMapsQueries) {
  if (!fs::exists(kBench)) GTEST_SKIP() << kBench << " not built";
  const std::string dir = torrt::test::tempDir("bench_map_flags");
  writeMaps(dir);
  writeMaps(dir, 0.3048, "wall_ft");
  const auto one = bench("--map '" + dir + "/wall.xyz'" + kRun + " --out '" + dir + "/one'");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two =
      bench("--map '" + dir + "/wall_w.xyz' --map '" + dir + "/wall_e.xyz'" + kRun + " --out '" + dir + "/two'");
  ASSERT_EQ(two.code, 0) << two.err;
  const auto ft = bench("--map '" + dir + "/wall_ft.xyz' --units ft" + kRun + " --out '" + dir + "/ft'");
  ASSERT_EQ(ft.code, 0) << ft.err;
  const json j1 = json::parse(slurp(dir + "/one/results.json"));
  const json j2 = json::parse(slurp(dir + "/two/results.json"));
  const json jf = json::parse(slurp(dir + "/ft/results.json"));
  ASSERT_EQ(j1.at("sets").size(), 1u);
  ASSERT_EQ(j1.at("sets")[0].at("query_list").size(), 10u);
  // The same points give the same seeded queries.
  EXPECT_EQ(j2.at("sets")[0].at("query_list"), j1.at("sets")[0].at("query_list"));
  EXPECT_EQ(j2.at("map").at("points"), j1.at("map").at("points"));
  EXPECT_EQ(j2.at("map").at("file").at("files").size(), 2u);
  EXPECT_EQ(j2.at("map").at("source").get<std::string>().find('\n'), std::string::npos);
  // In feet, scaled to metres: the same ground to 1e-6 ft, so the same query count and the
  // same C-space top.
  EXPECT_EQ(jf.at("map").at("unit_to_m").get<double>(), 0.3048);
  EXPECT_EQ(jf.at("map").at("points"), j1.at("map").at("points"));
  EXPECT_EQ(jf.at("sets")[0].at("query_list").size(), 10u);
  EXPECT_NEAR(jf.at("sets")[0].at("cspace_top_z_local_m").get<double>(),
              j1.at("sets")[0].at("cspace_top_z_local_m").get<double>(), 1e-4);
  EXPECT_TRUE(j1.at("map").at("crs").is_null());
  EXPECT_EQ(j1.at("map").at("unit_to_m").get<double>(), 1.0);
}

TEST(BenchMapFlags, CropKeepsEveryQueryInThePlanningBox) {
  if (!fs::exists(kBench)) GTEST_SKIP() << kBench << " not built";
  const std::string dir = torrt::test::tempDir("bench_map_crop");
  writeMaps(dir);
  // A 22 m wide strip around the gap: without the planning box, queries drawn over the loaded
  // points' footprint (y in [20, 42]) would reach within S + one cell of the strip's edges.
  const auto r = bench("--map '" + dir + "/wall.xyz' --crop 0,20,240,42" + kRun + " --out '" + dir + "/crop'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp(dir + "/crop/results.json"));
  // The planning box: the crop less S (3 m) plus one height cell (S / 8) on every side.
  const double keep = 3.0 + 0.375, x0 = 0 + keep, y0 = 20 + keep, x1 = 240 - keep, y1 = 42 - keep;
  ASSERT_GE(j.at("sets")[0].at("query_list").size(), 1u);
  for (const json& q : j.at("sets")[0].at("query_list"))
    for (const char* end : {"start", "goal"}) {
      const double x = q.at(end)[0].get<double>(), y = q.at(end)[1].get<double>();
      EXPECT_TRUE(x >= x0 && x <= x1 && y >= y0 && y <= y1) << end << " " << q.at(end).dump();
    }
  EXPECT_LT(j.at("map").at("points").get<double>(), 241.0 * 61.0 * 0.5);
  ASSERT_TRUE(j.at("map").contains("crop")) << j.at("map").dump();
  const json& crop = j.at("map").at("crop");
  EXPECT_NEAR(crop.at("keep_beyond_planning_box_m").get<double>(), keep, 1e-12);
  const json& pb = crop.at("planning_box_m");
  EXPECT_NEAR(pb[0].get<double>(), x0, 1e-9);
  EXPECT_NEAR(pb[1].get<double>(), y0, 1e-9);
  EXPECT_NEAR(pb[2].get<double>(), x1, 1e-9);
  EXPECT_NEAR(pb[3].get<double>(), y1, 1e-9);
}

TEST(BenchMapFlags, BadMapFlagsAreOneLineErrors) {
  if (!fs::exists(kBench)) GTEST_SKIP() << kBench << " not built";
  const std::string dir = torrt::test::tempDir("bench_map_bad");
  writeMaps(dir);
  const std::string m = "--map '" + dir + "/wall.xyz' --quiet --out '" + dir + "/bad'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --units yard", "--units: 'yard' is not m, ft, us-ft"},
      {" --classes 2,300", "--classes: '300' in '2,300' is not a class code"},
      {" --crop 1,2,3", "--crop: '1,2,3' is not X0,Y0,X1,Y1"},
      {" --crop 0,0,5,60", "--crop/--crop-margin: the crop is narrower than 2 x (S + one height cell)"},
      {" --crop-margin 5", "unknown flag '--crop-margin'"},
  };
  for (const auto& [flags, needle] : cases) {
    const auto r = bench(m + flags);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.err;
    EXPECT_NE(lastErrorLine(r.err).find(needle), std::string::npos) << flags << ": " << r.err;
  }
  const auto wf = bench("--warframe '" + dir + "' --units ft --quiet --out '" + dir + "/bad'");
  EXPECT_EQ(wf.code, 2) << wf.err;
  EXPECT_NE(lastErrorLine(wf.err).find("--units: applies to --map, not --warframe"), std::string::npos) << wf.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}
