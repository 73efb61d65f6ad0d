// A LAS file of over 2 M points is decoded on two threads (map_format::decodeRecords): the map
// holds the file's kept points in file order, and the class counts of both halves add up.
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

using namespace torrt;

TEST(ParallelLas, ALargeFileReadsAsOnePassWould) {
  constexpr std::size_t n = 2'250'000;
  test::LasTestFile f;
  f.minor = 2;
  f.format = 1;  // with GPS time: records of 28 bytes
  f.scale = Vec3(0.001, 0.001, 0.001);
  f.offset = Vec3(85'000.0, 446'000.0, 0.0);
  Rng rng(5);
  f.points.resize(n);
  std::size_t noise = 0;
  for (std::size_t i = 0; i < n; ++i) {
    test::LasTestPoint& p = f.points[i];
    p.x = static_cast<std::int32_t>(rng.below(1'200'000));  // 1.2 km
    p.y = static_cast<std::int32_t>(rng.below(1'000'000));
    p.z = static_cast<std::int32_t>(rng.below(40'000));
    p.cls = static_cast<std::uint8_t>(i % 23 == 0 ? 7 : (i % 31 == 0 ? 18 : 2 + i % 5));  // noise in both halves
    noise += p.cls == 7 || p.cls == 18;
  }
  const std::string file = test::writeBytes(test::tempDir("parallel_las"), "big.las", test::lasBytes(f));
  RawCloud info;
  CleaningOptions keep;
  keep.drop_duplicates = false;
  const MapPtr map = loadMap({file}, keep, MapReadOptions{}, &info);
  EXPECT_EQ(info.class_dropped, noise);
  ASSERT_EQ(map->size(), n - noise);
  std::size_t k = 0, wrong = 0;
  for (const test::LasTestPoint& p : f.points) {
    if (p.cls == 7 || p.cls == 18) continue;
    const Vec3 want(p.x * 0.001 + 85'000.0, p.y * 0.001 + 446'000.0, p.z * 0.001);
    const Vec3 got = map->toFile(map->points()[k++].cast<double>());
    if ((got - want).cwiseAbs().maxCoeff() > 1e-3 && ++wrong < 5)
      ADD_FAILURE() << "point " << k - 1 << ": " << got.transpose();
  }
  EXPECT_EQ(wrong, 0u);
  // The kept classes' counts, of both halves, are in the note.
  EXPECT_NE(info.classes_note.find("dropped {7: " + std::to_string(n / 23 + 1)), std::string::npos)
      << info.classes_note;
}
