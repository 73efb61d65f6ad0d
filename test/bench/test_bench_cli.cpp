// torrt_bench end to end on a small generated map: outputs, the re-verification columns, and the
// documented exit codes. Skipped when the app was not built (e.g. -DTORRT_BUILD_APPS=OFF).
#include "support/data.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const std::string kBench = TORRT_BINARY_DIR "/apps/torrt_bench";

using CliRun = torrt::test::CommandResult;
using torrt::test::slurp;

CliRun bench(const std::string& args) { return torrt::test::runCommand("'" + kBench + "' " + args); }

/// A 240 x 60 m airborne-like scene: ground every metre and a 12 m tall wall across the middle
/// with a gap, so a query from one end to the other has to find the gap.
std::string smallMap() {
  static const std::string path = [] {
    const std::string p = torrt::test::tempDir("bench_map") + "/wall.xyz";
    std::ofstream f(p);
    for (int x = 0; x <= 240; ++x)
      for (int y = 0; y <= 60; ++y) f << x << " " << y << " 0\n";
    for (int y = 0; y <= 60; ++y) {
      if (y >= 25 && y <= 37) continue;
      for (int z = 1; z <= 12; ++z) f << "120 " << y << " " << z << "\n";
    }
    return p;
  }();
  return path;
}

bool built() { return fs::exists(kBench); }

}  // namespace

TEST(BenchCli, PlannerComparisonWritesEveryOutput) {
  if (!built()) GTEST_SKIP() << kBench << " not built";
  const std::string dir = torrt::test::tempDir("bench_cli") + "/out";
  const CliRun r = bench("--map '" + smallMap() + "' --queries 2 --set low --ceiling-above-ground 10 --max-time 2 " +
                         "--planners torrt,RRTConnect --smooth --quiet --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"results.csv", "results.json", "summary.md", "time_low.svg"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const std::string csv = slurp(dir + "/results.csv");
  EXPECT_EQ(csv.rfind("set,planner,query,seed,status,solved,certified,time_s", 0), 0u);
  std::size_t rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_GE(rows, 1u + 2u * 6u);  // header + 2 queries x (6 torrt variants [+ 2 OMPL])
  // torrt's own paths are certified by construction: every solved torrt row has certified = 1.
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.find(",torrt") == std::string::npos) continue;
    if (line.find(",Solved,1,") != std::string::npos) {
      EXPECT_NE(line.find(",Solved,1,1,"), std::string::npos) << line;
    }
  }
  const std::string json = slurp(dir + "/results.json");
  EXPECT_NE(json.find("\"summary\""), std::string::npos);
  EXPECT_NE(json.find("\"query_list\""), std::string::npos);
  EXPECT_NE(slurp(dir + "/time_low.svg").find("<svg"), std::string::npos);
}

TEST(BenchCli, BadInputExitCodes) {
  if (!built()) GTEST_SKIP() << kBench << " not built";
  auto lastLine = [](const CliRun& r) {
    std::istringstream in(r.err);
    std::string line, last;
    while (std::getline(in, line))
      if (line.rfind("torrt_bench:", 0) == 0) last = line;
    return last;
  };
  CliRun r = bench("--map /no/such/map.ply");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(lastLine(r).find("/no/such/map.ply"), std::string::npos) << r.err;
  r = bench("--map '" + smallMap() + "' --set high");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(lastLine(r).find("--set"), std::string::npos);
  r = bench("--map '" + smallMap() + "' --planners nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(lastLine(r).find("'nope'"), std::string::npos);
  r = bench("--map '" + smallMap() + "' --max-time -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(lastLine(r).find("--max-time"), std::string::npos);
  r = bench("--warframe /no/such/dir");
  EXPECT_EQ(r.code, 3);
  r = bench("--frobnicate");
  EXPECT_EQ(r.code, 2);
  r = bench("");
  EXPECT_EQ(r.code, 2);
}

TEST(BenchCli, WarframeSampleIsSolvedAndNearTheOptimum) {
  TORRT_REQUIRE_REAL_MAPS();
  if (!built()) GTEST_SKIP() << kBench << " not built";
  const std::string wf = torrt::test::dataFile("warframe");
  TORRT_REQUIRE_DATA_FILE("warframe");
  // Only the small map, in a private folder of links, to keep the test fast.
  const std::string dir = torrt::test::tempDir("bench_wf");
  fs::create_symlink(wf + "/Simple.3dmap", dir + "/Simple.3dmap");
  fs::create_symlink(wf + "/Simple.3dmap.3dscen", dir + "/Simple.3dmap.3dscen");
  const CliRun r =
      bench("--warframe '" + dir + "' --problems 10 --warframe-optimize 0.1 --quiet --out '" + dir + "/out'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir + "/out/warframe.csv");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  int n = 0, solved = 0;
  while (std::getline(in, line)) {
    ++n;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string t; std::getline(ls, t, ',');) f.push_back(t);
    ASSERT_GE(f.size(), 9u) << line;
    if (f[2] != "1") continue;
    ++solved;
    EXPECT_EQ(f[3], "1") << "uncertified path: " << line;
    ASSERT_GE(f.size(), 12u) << line;
    EXPECT_EQ(f[11], "1") << "path closer than S to a voxel (brute force): " << line;
    const double optimal = std::stod(f[5]), smoothed = std::stod(f[7]), straight = std::stod(f[8]);
    EXPECT_GE(smoothed, straight - 1e-6) << line;  // no path beats the straight line
    EXPECT_LE(smoothed, 2.0 * optimal) << line;
  }
  EXPECT_EQ(n, 10);
  EXPECT_GE(solved, 9);
}

TEST(BenchCli, OutOfMemoryHasItsOwnExitCode) {
  // 2e12 backend points need ~48 TB: std::bad_alloc, which torrt_bench reported as an internal
  // error (exit 1) before it shared runMain with the other apps.
  if (!built()) GTEST_SKIP() << kBench << " not built";
#if defined(__SANITIZE_ADDRESS__)
  // ASan replaces operator new and aborts on an impossible request instead of throwing
  // std::bad_alloc: the exit code cannot be observed in the sanitizer build (the plain build
  // runs this test).
  GTEST_SKIP() << "AddressSanitizer aborts on allocation failure instead of throwing std::bad_alloc";
#endif
  const std::string out = torrt::test::tempDir("bench_oom") + "/never";
  const CliRun r =
      bench("--map '" + smallMap() + "' --compare-backends --backend-points 2000000000000 --quiet --out '" + out + "'");
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_NE(r.err.find("torrt_bench: error: out of memory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
