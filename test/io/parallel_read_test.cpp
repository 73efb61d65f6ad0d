// A binary body of over 2 M points is decoded on two threads (map_format::decodeRecords): the map
// must hold the file's points exactly as a single pass would, in file order, with the drops of
// both halves counted. Checked against the points the test wrote.
#include "support/data.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace torrt;

namespace {

constexpr std::size_t kPoints = 2'300'000;  // above decodeRecords' 2^21

/// Float x, y, z and an intensity byte in between (rows of 13 bytes), distinct points on a
/// 1200 m x 1000 m terrain around `origin`; rows in `bad` hold a NaN. A binary PLY, or with `pcd`
/// the same records as a binary PCD.
std::string writeCloud(const std::string& path, const Vec3& origin, const std::vector<std::size_t>& bad,
                       bool pcd = false) {
  std::ofstream out(path, std::ios::binary);
  if (pcd)
    out << "VERSION 0.7\nFIELDS x intensity y z\nSIZE 4 1 4 4\nTYPE F U F F\nCOUNT 1 1 1 1\nWIDTH " << kPoints
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << kPoints << "\nDATA binary\n";
  else
    out << "ply\nformat binary_little_endian 1.0\nelement vertex " << kPoints
        << "\nproperty float x\nproperty uchar intensity\nproperty float y\nproperty float z\nend_header\n";
  Rng rng(21);
  std::size_t next_bad = 0;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const double x = origin.x() + 1200.0 * rng.uniform();
    const double y = origin.y() + 1000.0 * rng.uniform();
    float v[3] = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(origin.z() + 30.0 * rng.uniform())};
    if (next_bad < bad.size() && bad[next_bad] == i) {
      v[1] = std::numeric_limits<float>::quiet_NaN();
      ++next_bad;
    }
    const unsigned char intensity = static_cast<unsigned char>(i);
    out.write(reinterpret_cast<const char*>(&v[0]), 4);
    out.write(reinterpret_cast<const char*>(&intensity), 1);
    out.write(reinterpret_cast<const char*>(&v[1]), 8);
  }
  return path;
}

/// The file's finite points (the float values it holds, in the file frame), in order.
std::vector<Vec3f> expected(const Vec3& origin, const std::vector<std::size_t>& bad, const Aabb& crop) {
  std::vector<Vec3f> pts;
  Rng rng(21);
  std::size_t next_bad = 0;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const double x = origin.x() + 1200.0 * rng.uniform();
    const double y = origin.y() + 1000.0 * rng.uniform();
    const Vec3f p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(origin.z() + 30.0 * rng.uniform()));
    if (next_bad < bad.size() && bad[next_bad] == i) {
      ++next_bad;
      continue;
    }
    if (crop.empty() || crop.contains(p.cast<double>())) pts.push_back(p);
  }
  return pts;
}

void expectSamePoints(const PointCloudMap& map, const std::vector<Vec3f>& want) {
  ASSERT_EQ(map.size(), want.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < want.size(); ++i)
    if ((map.toFile(map.points()[i].cast<double>()) - want[i].cast<double>()).cwiseAbs().maxCoeff() > 1e-3 &&
        ++wrong < 5)
      ADD_FAILURE() << "point " << i << " is " << map.toFile(map.points()[i].cast<double>()).transpose()
                    << ", the file has " << want[i].transpose();
  EXPECT_EQ(wrong, 0u);
}

}  // namespace

TEST(ParallelRead, ALargeBodyReadsAsOnePassWould) {
  const std::string dir = torrt::test::tempDir("parallel_read");
  const Vec3 origin(0.0, 0.0, 0.0);
  // NaN rows in the first records, in both halves and at the very end.
  const std::vector<std::size_t> bad = {3, 1000, 500'000, 1'150'500, 1'700'000, kPoints - 1};
  const std::string file = writeCloud(dir + "/big.ply", origin, bad);
  RawCloud info;
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr map = loadMap({file}, keep, MapReadOptions{}, &info);
  EXPECT_EQ(info.non_finite_dropped, bad.size());
  ASSERT_TRUE(map->offset().isZero());
  // Local points equal the file's floats exactly.
  const std::vector<Vec3f> want = expected(origin, bad, Aabb());
  ASSERT_EQ(map->size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(map->points()[i], want[i]) << "point " << i;
  // A crop drops points in both halves; both halves' counts are summed.
  MapReadOptions cropped;
  cropped.crop = Aabb(Vec3(100, 100, -1e9), Vec3(700, 600, 1e9));
  const MapPtr c = loadMap({file}, keep, cropped, &info);
  const std::vector<Vec3f> in_crop = expected(origin, bad, cropped.crop);
  EXPECT_EQ(info.crop_dropped, want.size() - in_crop.size());
  expectSamePoints(*c, in_crop);
}

TEST(ParallelRead, ALargePcdBodyReadsAsOnePassWould) {
  const std::string dir = torrt::test::tempDir("parallel_read_pcd");
  const Vec3 origin(0.0, 0.0, 0.0);
  const std::vector<std::size_t> bad = {0, 1'200'000, kPoints - 2};
  const std::string file = writeCloud(dir + "/big.pcd", origin, bad, true);
  RawCloud info;
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr map = loadMap({file}, keep, MapReadOptions{}, &info);
  EXPECT_EQ(info.non_finite_dropped, bad.size());
  const std::vector<Vec3f> want = expected(origin, bad, Aabb());
  ASSERT_EQ(map->size(), want.size());
  ASSERT_TRUE(map->offset().isZero());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(map->points()[i], want[i]) << "point " << i;
}

TEST(ParallelRead, AFirstPointOffTheMapOriginIsDecodedAgainExactly) {
  // RD New-sized coordinates: the first point's origin guess is not the map's, so the body is
  // decoded a second time with the map's offset.
  const std::string dir = torrt::test::tempDir("parallel_read_rd");
  const Vec3 origin(84'700.0, 446'600.0, -5.0);
  const std::vector<std::size_t> bad = {7, 2'000'000};
  const std::string file = writeCloud(dir + "/rd.ply", origin, bad);
  RawCloud info;
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr map = loadMap({file}, keep, MapReadOptions{}, &info);
  EXPECT_EQ(info.non_finite_dropped, bad.size());
  EXPECT_FALSE(map->offset().isZero());
  expectSamePoints(*map, expected(origin, bad, Aabb()));
}
