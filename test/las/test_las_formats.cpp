// The format matrix: LAS 1.0-1.4 x every point format each version defines, with and without
// extra bytes, written by the test's own writer and read back; every coordinate and class must
// come back exactly.
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/las.hpp"

#include <gtest/gtest.h>

#include <tuple>

namespace torrt {
namespace {

using test::LasTestFile;

struct MatrixCase {
  int minor;
  int format;
  std::uint16_t extra;
};

std::vector<MatrixCase> matrix() {
  std::vector<MatrixCase> cases;
  const int max_format[] = {1, 1, 3, 5, 10};  // the formats LAS 1.0, 1.1, ... 1.4 define
  for (int minor = 0; minor <= 4; ++minor)
    for (int format = 0; format <= max_format[minor]; ++format)
      for (std::uint16_t extra : {std::uint16_t{0}, std::uint16_t{7}}) cases.push_back({minor, format, extra});
  return cases;
}

class LasMatrix : public ::testing::TestWithParam<MatrixCase> {};

TEST_P(LasMatrix, EveryCoordinateAndClassComesBackExactly) {
  const MatrixCase mc = GetParam();
  LasTestFile f;
  f.minor = mc.minor;
  f.format = mc.format;
  f.extra_bytes = mc.extra;
  f.points = test::lasTestPoints(1000, mc.format <= 5 ? 31 : 255, 17u + static_cast<std::uint32_t>(mc.format));
  f.vlrs.push_back({"torrt", 1, std::string(33, 'v')});
  const std::string name =
      "m" + std::to_string(mc.minor) + "_" + std::to_string(mc.format) + "_" + std::to_string(mc.extra) + ".las";
  const std::string path = test::writeBytes(test::tempDir("las_matrix"), name, test::lasBytes(f));

  LasReadOptions all;
  all.drop_classes.clear();
  const LasCloud c = readLas(path, all);
  const LasHeader& h = c.info.header;
  EXPECT_EQ(h.version_major, 1);
  EXPECT_EQ(h.version_minor, mc.minor);
  EXPECT_EQ(h.point_format, mc.format);
  EXPECT_EQ(h.record_length, lasPointFormatSize(mc.format) + mc.extra);
  EXPECT_EQ(h.point_count, f.points.size());
  EXPECT_EQ(h.vlr_count, 1u);
  ASSERT_EQ(c.info.vlrs.size(), 1u);
  EXPECT_EQ(c.info.vlrs[0].user_id, "torrt");
  EXPECT_EQ(c.info.vlrs[0].data_length, 33u);
  EXPECT_EQ(c.info.format, "las-1." + std::to_string(mc.minor) + "-pdrf" + std::to_string(mc.format));
  EXPECT_EQ(h.system_identifier, "torrt test");
  EXPECT_EQ(h.generating_software, "las_writer");
  EXPECT_EQ(c.non_finite_dropped, 0u);
  ASSERT_EQ(c.points.size(), f.points.size());
  ASSERT_EQ(c.classes.size(), f.points.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const auto& p = f.points[i];
    const Vec3 want(p.x * f.scale.x() + f.offset.x(), p.y * f.scale.y() + f.offset.y(),
                    p.z * f.scale.z() + f.offset.z());
    if (c.points[i] != want || c.classes[i] != p.cls) ++wrong;
  }
  EXPECT_EQ(wrong, 0u);
}

INSTANTIATE_TEST_SUITE_P(VersionsAndFormats, LasMatrix, ::testing::ValuesIn(matrix()),
                         [](const ::testing::TestParamInfo<MatrixCase>& i) {
                           return "v1" + std::to_string(i.param.minor) + "_pdrf" + std::to_string(i.param.format) +
                                  "_extra" + std::to_string(i.param.extra);
                         });

TEST(LasRead, FormatSizesAreTheSpecificationsOnes) {
  const std::size_t want[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  for (int f = 0; f <= 10; ++f) EXPECT_EQ(lasPointFormatSize(f), want[f]) << f;
  EXPECT_EQ(lasPointFormatSize(11), 0u);
  EXPECT_EQ(lasPointFormatSize(-1), 0u);
}

TEST(LasRead, AFormatLaterThanTheVersionIsReadAsWritten) {
  LasTestFile f;
  f.minor = 2;
  f.format = 6;  // defined by 1.4 only
  f.points = test::lasTestPoints(5, 255, 12);
  const std::string path = test::writeBytes(test::tempDir("las_late"), "late.las", test::lasBytes(f));
  const LasCloud c = readLas(path, LasReadOptions{{}, {}});
  ASSERT_EQ(c.points.size(), 5u);
  EXPECT_EQ(c.classes[4], f.points[4].cls);
  EXPECT_EQ(c.points[4].x(), f.points[4].x * f.scale.x() + f.offset.x());
}

TEST(LasRead, EmptyFileHasNoPoints) {
  LasTestFile f;
  f.minor = 4;
  f.format = 6;
  const std::string path = test::writeBytes(test::tempDir("las_empty"), "empty.las", test::lasBytes(f));
  const LasCloud c = readLas(path);
  EXPECT_EQ(c.info.header.point_count, 0u);
  EXPECT_TRUE(c.points.empty());
}

TEST(LasRead, Las14LegacyCountIsUsedWhereThe64BitCountIsZero) {
  LasTestFile f;
  f.minor = 4;
  f.format = 1;
  f.points = test::lasTestPoints(10, 31, 3);
  std::string b = test::lasBytes(f);
  test::putU64(b, 247, 0);  // some 1.4 writers fill only the legacy count
  const std::string path = test::writeBytes(test::tempDir("las_legacy"), "legacy.las", b);
  EXPECT_EQ(readLas(path, LasReadOptions{{}, {}}).points.size(), 10u);
}

TEST(LasRead, Las14WithEvlrsReadsThemAndThePoints) {
  LasTestFile f;
  f.minor = 4;
  f.format = 7;
  f.points = test::lasTestPoints(50, 255, 5);
  f.evlrs.push_back({"torrt", 9, std::string(100000, 'e')});  // longer than a VLR may be
  f.evlrs.push_back({"LASF_Projection", 2112, "PROJCS[\"x\",UNIT[\"metre\",1]]"});
  const std::string path = test::writeBytes(test::tempDir("las_evlr"), "evlr.las", test::lasBytes(f));
  const LasCloud c = readLas(path, LasReadOptions{{}, {}});
  EXPECT_EQ(c.points.size(), 50u);
  EXPECT_EQ(c.info.header.evlr_count, 2u);
  ASSERT_EQ(c.info.vlrs.size(), 2u);
  EXPECT_TRUE(c.info.vlrs[0].extended);
  EXPECT_EQ(c.info.vlrs[0].data_length, 100000u);
  EXPECT_EQ(c.info.crs.wkt, "PROJCS[\"x\",UNIT[\"metre\",1]]");
  EXPECT_TRUE(c.info.crs.horizontal_unit_stated);
}

TEST(LasRead, InfoReadsTheHeaderWithoutThePoints) {
  LasTestFile f;
  f.minor = 3;
  f.format = 5;
  f.points = test::lasTestPoints(20, 31, 8);
  const std::string path = test::writeBytes(test::tempDir("las_info"), "info.las", test::lasBytes(f));
  const LasInfo info = readLasInfo(path);
  EXPECT_EQ(info.header.point_count, 20u);
  EXPECT_EQ(info.header.scale, f.scale);
  EXPECT_EQ(info.header.offset, f.offset);
  EXPECT_EQ(info.header.bounds.max_m, Vec3(1e6, 1e6 + 1, 1e6 + 2));
  EXPECT_EQ(info.header.bounds.min_m, Vec3(-1e6, -1e6 - 1, -1e6 - 2));
  EXPECT_EQ(info.format, "las-1.3-pdrf5");
}

TEST(LasRead, HugeScaleGivesNonFinitePointsThatAreDroppedAndCounted) {
  LasTestFile f;
  f.scale = Vec3(1e308, 1, 1);
  f.offset = Vec3::Zero();
  f.points = test::lasTestPoints(100, 31, 9);  // |x| >= 2 overflows to infinity
  const std::string path = test::writeBytes(test::tempDir("las_inf"), "inf.las", test::lasBytes(f));
  const LasCloud c = readLas(path, LasReadOptions{{}, {}});
  EXPECT_GT(c.non_finite_dropped, 90u);
  EXPECT_EQ(c.points.size() + c.non_finite_dropped, 100u);
  for (const Vec3& p : c.points) EXPECT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace torrt
