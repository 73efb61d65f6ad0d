// AHN3 in absolute RD New coordinates (x ~ 85 km, y ~ 447 km) as a double-precision PLY, written
// here in the test's folder from the shared map: every point loads within 1 mm of the file, and a
// plan's path starts and ends within 1 mm of the requested points.
#include "support/data.hpp"
#include "support/process.hpp"

#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// The shared AHN3 PLY read byte by byte (float x y z, ushort, uchar), without torrt.
std::vector<double> readAhnXyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
  std::vector<double> xyz(3 * n);
  char rec[15];
  for (std::size_t i = 0; i < n && in.read(rec, sizeof rec); ++i) {
    float f[3];
    std::memcpy(f, rec, sizeof f);
    for (int a = 0; a < 3; ++a) xyz[3 * i + a] = f[a];
  }
  return xyz;
}

TEST(RdNewPrecision, DoublePlyPointsAndPathEndsStayWithinAMillimetre) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string src = torrt::test::dataFile("ahn3_delft_merged.ply");
  TORRT_REQUIRE_DATA_FILE("ahn3_delft_merged.ply");
  // The file's comment: add (84808, 447412, 0) to get RD New coordinates.
  const double ox = 84808.0, oy = 447412.0;
  std::vector<double> xyz = readAhnXyz(src);
  ASSERT_GT(xyz.size(), 3u * 800000);
  for (std::size_t i = 0; i < xyz.size(); i += 3) xyz[i] += ox, xyz[i + 1] += oy;
  const std::string dir = torrt::test::tempDir("rdnew");
  const std::string file = dir + "/ahn3_rdnew_double.ply";
  {
    std::ofstream out(file, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment AHN3 Delft in RD New (EPSG:28992), test data\nelement vertex "
        << xyz.size() / 3 << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    out.write(reinterpret_cast<const char*>(xyz.data()), static_cast<std::streamsize>(xyz.size() * sizeof(double)));
  }
  torrt::CleaningOptions keep_all;
  keep_all.drop_duplicates = false;  // point i of the map is point i of the file
  const torrt::MapPtr map = torrt::loadMap(file, keep_all);
  ASSERT_EQ(map->size(), xyz.size() / 3);
  double worst = 0.0;
  for (std::size_t i = 0; i < map->size(); ++i) {
    const torrt::Vec3 p = map->toFile(map->points()[i].cast<double>());
    worst = std::max(worst, (p - torrt::Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-3) << "largest per-axis difference from the file";
  EXPECT_FALSE(map->offset().isZero());

  // A plan between absolute coordinates: path.csv's ends are the requested points (to its 0.1 mm).
  const torrt::Vec3 start(190.8 + ox, 91.3 + oy, 12.89), goal(78.8 + ox, 224.3 + oy, 7.89);
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd,
                "'%s/apps/torrt_plan' --max-time 600 --map '%s' --start %.4f,%.4f,%.4f --goal %.4f,%.4f,%.4f --seed 5 "
                "--step-size 5 "
                "--safe-dist 3 --ceiling 13.394 --smoother shortcut --quiet --out '%s/plan'",
                TORRT_BINARY_DIR, file.c_str(), start.x(), start.y(), start.z(), goal.x(), goal.y(), goal.z(),
                dir.c_str());
  const auto r = torrt::test::runCommand(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(torrt::test::slurp(dir + "/plan/path.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<torrt::Vec3> rows;
  while (std::getline(csv, line)) {
    double v[3];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &v[0], &v[1], &v[2]), 3) << line;
    rows.emplace_back(v[0], v[1], v[2]);
  }
  ASSERT_GE(rows.size(), 2u);
  EXPECT_LT((rows.front() - start).cwiseAbs().maxCoeff(), 1e-3) << rows.front().transpose();
  EXPECT_LT((rows.back() - goal).cwiseAbs().maxCoeff(), 1e-3) << rows.back().transpose();
}

}  // namespace
