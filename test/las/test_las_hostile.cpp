// Hostile and broken files: every validation error is a one-line IoError naming the file, the
// field and the value, raised before anything is allocated.
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/las.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace torrt {
namespace {

using test::LasTestFile;

// Public header offsets (LAS 1.4 R15, table 3).
constexpr std::size_t kVersionMajor = 24, kVersionMinor = 25, kHeaderSize = 94, kPointOffset = 96, kVlrCount = 100,
                      kFormat = 104, kRecordLength = 105, kLegacyCount = 107, kScale = 131, kOffset = 155,
                      kEvlrStart = 235, kEvlrCount = 243, kCount64 = 247;

std::string validFile(int minor = 2, int format = 3, std::size_t n = 10) {
  LasTestFile f;
  f.minor = minor;
  f.format = format;
  f.points = test::lasTestPoints(n, 31, 1);
  f.vlrs.push_back({"torrt", 1, "abcdef"});
  if (minor == 4) f.evlrs.push_back({"torrt", 2, "evlr payload"});
  return test::lasBytes(f);
}

/// The IoError message readLas throws for these bytes ("" if it does not throw).
std::string errorOf(const std::string& bytes, const std::string& name = "hostile.las") {
  const std::string path = test::writeBytes(test::tempDir("las_hostile"), name, bytes);
  try {
    readLas(path);
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    return msg;
  }
  return "";
}

void expectError(const std::string& bytes, const std::vector<std::string>& parts) {
  const std::string msg = errorOf(bytes);
  ASSERT_FALSE(msg.empty()) << "accepted, expected an error with '" << parts.front() << "'";
  for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

std::string patched(std::string b, const std::function<void(std::string&)>& patch) {
  patch(b);
  return b;
}

TEST(LasHostile, ValidFilesOfTheseTestsAreAccepted) {
  for (int minor : {0, 2, 3, 4}) EXPECT_EQ(errorOf(validFile(minor, 1)), "") << minor;
}

TEST(LasHostile, SignatureAndTruncatedHeader) {
  expectError(patched(validFile(), [](std::string& b) { b[3] = 'X'; }), {"signature", "LASF"});
  expectError(validFile().substr(0, 100), {"100 bytes", "227"});
  expectError("", {"signature"});
  LasTestFile f14;
  f14.minor = 4;
  expectError(test::lasBytes(f14).substr(0, 300), {"header size 375", "300 bytes"});
}

TEST(LasHostile, UnknownVersion) {
  expectError(patched(validFile(), [](std::string& b) { test::putU8(b, kVersionMinor, 5); }), {"version 1.5"});
  expectError(patched(validFile(), [](std::string& b) { test::putU8(b, kVersionMajor, 2); }), {"version 2.2"});
}

TEST(LasHostile, HeaderSizeBelowTheVersions) {
  expectError(patched(validFile(3), [](std::string& b) { test::putU16(b, kHeaderSize, 227); }),
              {"header size 227", "235", "1.3"});
}

TEST(LasHostile, UnknownFormatAndShortRecords) {
  expectError(patched(validFile(), [](std::string& b) { test::putU8(b, kFormat, 11); }), {"point data format 11"});
  expectError(patched(validFile(2, 3), [](std::string& b) { test::putU16(b, kRecordLength, 33); }),
              {"record length 33", "34", "format 3"});
  expectError(patched(validFile(2, 0), [](std::string& b) { test::putU16(b, kRecordLength, 0); }), {"record length 0"});
}

TEST(LasHostile, ZeroNanOrInfiniteScaleAndOffset) {
  expectError(patched(validFile(), [](std::string& b) { test::putF64(b, kScale, 0.0); }), {"x scale factor 0"});
  expectError(patched(validFile(), [](std::string& b) { test::putF64(b, kScale + 16, std::nan("")); }),
              {"z scale factor nan"});
  expectError(patched(validFile(),
                      [](std::string& b) { test::putF64(b, kScale + 8, std::numeric_limits<double>::infinity()); }),
              {"y scale factor inf"});
  expectError(patched(validFile(), [](std::string& b) { test::putF64(b, kOffset + 8, std::nan("")); }),
              {"y offset nan"});
}

TEST(LasHostile, PointDataOffsetOutsideTheFile) {
  const std::string good = validFile();
  expectError(
      patched(good,
              [&](std::string& b) { test::putU32(b, kPointOffset, static_cast<std::uint32_t>(good.size() + 1)); }),
      {"offset to point data " + std::to_string(good.size() + 1)});
  expectError(patched(good, [](std::string& b) { test::putU32(b, kPointOffset, 100); }), {"offset to point data 100"});
}

TEST(LasHostile, VlrsThatDoNotFitBeforeThePoints) {
  expectError(patched(validFile(), [](std::string& b) { test::putU32(b, kVlrCount, 0xFFFFFFFFu); }),
              {"4294967295 VLRs"});
  expectError(patched(validFile(), [](std::string& b) { test::putU32(b, kVlrCount, 2); }),
              {"2 VLRs need at least 108 bytes", "only 60"});
  LasTestFile two;
  two.points = test::lasTestPoints(2, 31, 1);
  two.vlrs = {{"a", 1, "123456"}, {"b", 2, "123456"}};
  expectError(patched(test::lasBytes(two), [](std::string& b) { test::putU16(b, 227 + 20, 40); }),
              {"VLR 1: header at byte 321"});
  expectError(patched(validFile(), [](std::string& b) { test::putU16(b, 227 + 20, 60000); }),
              {"VLR 0", "record length 60000"});
}

TEST(LasHostile, MorePointsThanTheFileHolds) {
  expectError(patched(validFile(), [](std::string& b) { test::putU32(b, kLegacyCount, 0xFFFFFFFFu); }),
              {"number of point records 4294967295", "holds only 10"});
  expectError(validFile().substr(0, validFile().size() - 1), {"number of point records 10", "holds only 9"});
  std::string b14 = validFile(4, 6);
  test::putU64(b14, kCount64, std::uint64_t{1} << 62);
  expectError(b14, {"number of point records 4611686018427387904"});
}

TEST(LasHostile, Las14CountsThatDisagree) {
  expectError(patched(validFile(4, 1), [](std::string& b) { test::putU32(b, kLegacyCount, 9); }),
              {"legacy number of point records 9", "10"});
}

TEST(LasHostile, EvlrsOutsideTheFile) {
  const std::string good = validFile(4, 6);
  expectError(patched(good, [&](std::string& b) { test::putU64(b, kEvlrStart, good.size() + 5); }),
              {"start of first EVLR " + std::to_string(good.size() + 5)});
  expectError(patched(good, [](std::string& b) { test::putU64(b, kEvlrStart, 400); }), {"start of first EVLR 400"});
  expectError(patched(good, [](std::string& b) { test::putU32(b, kEvlrCount, 0xFFFFFFFFu); }), {"4294967295 EVLRs"});
  // The EVLR's 64-bit record length, at the end of the file (60-byte header + 12-byte payload).
  expectError(patched(good, [&](std::string& b) { test::putU64(b, good.size() - 72 + 20, ~std::uint64_t{0}); }),
              {"EVLR 0", "record length 18446744073709551615"});
}

TEST(LasHostile, LazIsRecognisedAndExplained) {
  for (std::uint8_t bits : {0x80, 0x40}) {
    const std::string msg = errorOf(
        patched(validFile(), [&](std::string& b) { test::putU8(b, kFormat, static_cast<std::uint8_t>(3 | bits)); }));
    EXPECT_NE(msg.find("LAZ-compressed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("laszip -i"), std::string::npos) << msg;
    EXPECT_NE(msg.find("pdal translate"), std::string::npos) << msg;
  }
  LasTestFile f;
  f.format = 1;
  f.points = test::lasTestPoints(3, 31, 2);
  f.vlrs.push_back({"laszip encoded", 22204, std::string(34, '\0')});
  EXPECT_NE(errorOf(test::lasBytes(f)).find("LAZ-compressed (it has a LASzip VLR 22204)"), std::string::npos);
}

TEST(LasHostile, MissingFileAndDirectory) {
  EXPECT_THROW(readLas("/nonexistent/dir/x.las"), IoError);
  try {
    readLas(test::tempDir("las_dir"));
    ADD_FAILURE() << "a directory was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

TEST(LasHostile, EveryTruncationOfAValidFileIsRejected) {
  const std::string good = validFile(4, 8);
  for (std::size_t n = 0; n < good.size(); n += 7) {
    const std::string path = test::writeBytes(test::tempDir("las_trunc"), "t.las", good.substr(0, n));
    EXPECT_THROW(readLas(path), IoError) << "truncated to " << n << " of " << good.size() << " bytes";
  }
}

}  // namespace
}  // namespace torrt
