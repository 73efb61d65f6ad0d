// Every Warframe map through torrt_plan as a user runs it (--map-kind full3d --safe-dist 0.9,
// the default planner), with and without --optimize-time: solved, inside the declared grid, and
// every path.csv segment at least S from every blocked voxel by brute force (the voxel file read
// here, not through the library). The plans are bounded by iterations and the restarts by
// --optimize-rounds, never by the clock. The large sample is torrt_bench --warframe
// (docs/benchmarks.md); this one stays small for the ctest and sanitizer runs.
#include "support/data.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using P3 = std::array<double, 3>;

struct Grid {
  long long nx = 0, ny = 0, nz = 0;
  std::vector<P3> blocked;
};

Grid readGrid(const std::string& path) {
  std::ifstream in(path);
  Grid g;
  std::string tag;
  in >> tag >> g.nx >> g.ny >> g.nz;
  for (long long x, y, z; in >> x >> y >> z;) g.blocked.push_back({double(x), double(y), double(z)});
  return g;
}

/// The problems of a .3dscen with an optimal length of at least min_len: start, goal.
std::vector<std::pair<P3, P3>> readProblems(const std::string& path, double min_len) {
  std::ifstream in(path);
  std::vector<std::pair<P3, P3>> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double v[8];
    int n = 0;
    while (n < 8 && ls >> v[n]) ++n;
    if (n == 8 && v[6] >= min_len) out.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}});
  }
  return out;
}

std::vector<P3> readPathCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::vector<P3> out;
  while (std::getline(in, line)) {
    P3 p{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &p[0], &p[1], &p[2]) == 3) out.push_back(p);
  }
  return out;
}

double segmentPointDistance(const P3& a, const P3& b, const P3& v) {
  double d[3], w[3], dd = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    d[i] = b[i] - a[i];
    w[i] = v[i] - a[i];
    dd += d[i] * d[i];
    t += w[i] * d[i];
  }
  t = dd > 0 ? std::clamp(t / dd, 0.0, 1.0) : 0.0;
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (a[i] + t * d[i] - v[i]) * (a[i] + t * d[i] - v[i]);
  return std::sqrt(s);
}

}  // namespace

TEST(Warframe, EveryMapSolvedByTheDefaultAndCheckedAgainstEveryVoxel) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string wf = torrt::test::dataFile("warframe");
  TORRT_REQUIRE_DATA_FILE("warframe");
  const std::string exe = TORRT_BINARY_DIR "/apps/torrt_plan";
  constexpr double kS = 0.9;
  int runs = 0, optimized = 0;
  for (const char* name : {"A1", "BC1", "DA1", "Complex", "Simple"}) {
    const std::string map = wf + "/" + name + ".3dmap";
    const Grid g = readGrid(map);
    ASSERT_FALSE(g.blocked.empty()) << map;
    const auto problems = readProblems(map + ".3dscen", 40.0);
    ASSERT_GE(problems.size(), 2u) << map;
    // One fixed problem per map; every other map with anytime shortening.
    {
      const bool k = runs % 2 == 1;
      const auto& [s, g_end] = problems[(std::size_t(runs) * 7919 + 101) % problems.size()];
      char ends[256];
      std::snprintf(ends, sizeof ends, "--start %g,%g,%g --goal %g,%g,%g", s[0], s[1], s[2], g_end[0], g_end[1],
                    g_end[2]);
      const std::string dir = torrt::test::tempDir("warframe") + "/" + name;
      const std::string cmd = "'" + exe + "' --quiet --map '" + map +
                              "' --map-kind full3d --safe-dist 0.9 --max-time 600 " + ends +
                              (k ? " --optimize-time 3600 --optimize-rounds 3" : "") + " --out '" + dir + "'";
      const auto res = torrt::test::runCommand(cmd);
      ASSERT_EQ(res.code, 0) << cmd << "\n" << res.err;
      const std::vector<P3> path = readPathCsv(torrt::test::slurp(dir + "/path.csv"));
      ASSERT_GE(path.size(), 2u) << cmd;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(path.front()[i], s[i], 1e-4) << cmd;
        EXPECT_NEAR(path.back()[i], g_end[i], 1e-4) << cmd;
      }
      const double lim[3] = {double(g.nx - 1), double(g.ny - 1), double(g.nz - 1)};
      double closest = 1e300;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(path[i][a], -1e-4) << cmd;
          EXPECT_LE(path[i][a], lim[a] + 1e-4) << cmd;
        }
        for (const P3& v : g.blocked) closest = std::min(closest, segmentPointDistance(path[i], path[i + 1], v));
      }
      // path.csv is rounded to 0.1 mm: allow that much.
      EXPECT_GE(closest, kS - 2e-4) << cmd << ": path.csv comes within " << closest << " of a blocked voxel";
      const std::string plan = torrt::test::slurp(dir + "/plan.json");
      EXPECT_NE(plan.find("\"algorithm\""), std::string::npos);
      if (k) {
        EXPECT_NE(plan.find("\"optimization\""), std::string::npos);
        ++optimized;
      }
      ++runs;
    }
  }
  EXPECT_EQ(runs, 5);
  EXPECT_EQ(optimized, 2);
}

// Simple, 57,76,54 -> 49,64,45, seed 2046: the min-snap time allocation of the shortcut path
// diverges (the curve would need ~1e52 s). The smoother returns its certified polyline fallback
// and torrt_plan writes it, instead of failing with "no trajectory".
TEST(Warframe, DivergedMinSnapFallsBackToThePolyline) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string map = torrt::test::dataFile("warframe/Simple.3dmap");
  TORRT_REQUIRE_DATA_FILE("warframe/Simple.3dmap");
  const std::string dir = torrt::test::tempDir("warframe_fallback");
  const std::string cmd = "'" TORRT_BINARY_DIR "/apps/torrt_plan' --max-time 600 --quiet --map '" + map +
                          "' --map-kind full3d --safe-dist 0.9 --seed 2046 --start 57,76,54 --goal 49,64,45 --out '" +
                          dir + "'";
  const auto res = torrt::test::runCommand(cmd);
  ASSERT_EQ(res.code, 0) << res.err;
  const std::string plan = torrt::test::slurp(dir + "/plan.json");
  EXPECT_NE(plan.find("\"smoothing_status\": \"repair_failed\""), std::string::npos)
      << plan.substr(plan.find("\"smoothing\""), 600);
  EXPECT_NE(plan.find("returned the polyline fallback"), std::string::npos);
  const std::vector<P3> path = readPathCsv(torrt::test::slurp(dir + "/path.csv"));
  const Grid g = readGrid(map);
  double closest = 1e300;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    for (const P3& v : g.blocked) closest = std::min(closest, segmentPointDistance(path[i], path[i + 1], v));
  EXPECT_GE(closest, 0.9 - 2e-4);
}
