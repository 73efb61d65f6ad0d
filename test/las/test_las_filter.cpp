// The class filter: keep_classes / drop_classes, the per-class counts, and which byte holds the
// class in formats 0-5 (low 5 bits of byte 15) and 6-10 (byte 16).
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/io/las.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace torrt {
namespace {

std::string fileWithClasses(int minor, int format, int max_class, std::size_t n) {
  test::LasTestFile f;
  f.minor = minor;
  f.format = format;
  f.points = test::lasTestPoints(n, max_class, 4);
  for (auto& p : f.points) p.flags = 0xE0;  // formats 0-5: synthetic, key-point and withheld set
  return test::writeBytes(test::tempDir("las_filter"), "f" + std::to_string(format) + ".las", test::lasBytes(f));
}

TEST(LasFilter, DefaultDropsNoiseClasses7And18) {
  const LasCloud c = readLas(fileWithClasses(4, 6, 20, 210));  // classes 0..20, 10 points each
  EXPECT_EQ(c.dropped_by_class[7], 10u);
  EXPECT_EQ(c.dropped_by_class[18], 10u);
  EXPECT_EQ(c.kept_by_class[7], 0u);
  EXPECT_EQ(c.kept_by_class[18], 0u);
  for (int k = 0; k <= 20; ++k) {
    if (k != 7 && k != 18) {
      EXPECT_EQ(c.kept_by_class[k], 10u) << k;
    }
  }
  EXPECT_EQ(c.points.size(), 190u);
  EXPECT_EQ(std::count(c.classes.begin(), c.classes.end(), 7), 0);
  EXPECT_EQ(std::count(c.classes.begin(), c.classes.end(), 18), 0);
}

TEST(LasFilter, KeepClassesKeepsOnlyThoseAndCountsTheRest) {
  LasReadOptions o;
  o.keep_classes = {2, 7};  // drop_classes still removes 7
  const LasCloud c = readLas(fileWithClasses(4, 6, 20, 210), o);
  EXPECT_EQ(c.points.size(), 10u);
  EXPECT_EQ(c.kept_by_class[2], 10u);
  EXPECT_EQ(c.dropped_by_class[7], 10u);
  EXPECT_EQ(c.dropped_by_class[0], 10u);
  for (std::uint8_t k : c.classes) EXPECT_EQ(k, 2);
  std::uint64_t total = 0;
  for (int k = 0; k < 256; ++k) total += c.kept_by_class[k] + c.dropped_by_class[k];
  EXPECT_EQ(total, 210u);
}

TEST(LasFilter, LegacyFormatsIgnoreTheFlagBitsOfTheClassificationByte) {
  // Class 7 stored as 0xE7 (with the withheld bit): still class 7, still dropped.
  const LasCloud c = readLas(fileWithClasses(2, 3, 31, 320));
  EXPECT_EQ(c.dropped_by_class[7], 10u);
  EXPECT_EQ(c.dropped_by_class[18], 10u);
  for (int k = 32; k < 256; ++k) EXPECT_EQ(c.kept_by_class[k] + c.dropped_by_class[k], 0u) << k;
  EXPECT_EQ(c.kept_by_class[31], 10u);
}

TEST(LasFilter, ExtendedFormatsUseTheWholeClassByte) {
  LasReadOptions o;
  o.drop_classes = {200};
  const LasCloud c = readLas(fileWithClasses(4, 8, 255, 512), o);  // classes 0..255, 2 points each
  EXPECT_EQ(c.dropped_by_class[200], 2u);
  EXPECT_EQ(c.kept_by_class[255], 2u);
  EXPECT_EQ(c.kept_by_class[7], 2u);
  EXPECT_EQ(c.points.size(), 510u);
}

}  // namespace
}  // namespace torrt
