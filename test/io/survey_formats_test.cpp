// Survey data as it comes: PLY and PCD with integer and double coordinates, unit factors for
// formats without metadata, tiles merged into one map, and the crop box. Every map is written in
// the test's temp dir; the expected values are computed here from the bytes written.
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace torrt;
namespace fs = std::filesystem;

namespace {

std::string writeFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string p = (fs::path(dir) / name).string();
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

void expectIoError(const std::string& path, const std::string& needle, const MapReadOptions& o = {}) {
  try {
    readPointCloudFile(path, o);
    ADD_FAILURE() << path << ": accepted";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_NE(what.find(fs::path(path).filename().string()), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

/// `v` as `bytes` bytes of the given byte order (two's complement for negatives).
std::string intBytes(long long v, int bytes, bool big) {
  std::string out(static_cast<std::size_t>(bytes), '\0');
  const auto u = static_cast<unsigned long long>(v);
  for (int i = 0; i < bytes; ++i)
    out[static_cast<std::size_t>(big ? bytes - 1 - i : i)] = static_cast<char>((u >> (8 * i)) & 0xff);
  return out;
}

struct IntType {
  const char* name;
  int bytes;
  long long lo, hi;
};
const IntType kPlyInts[] = {{"char", 1, -128, 127},
                            {"uchar", 1, 0, 255},
                            {"int8", 1, -128, 127},
                            {"uint8", 1, 0, 255},
                            {"short", 2, -32768, 32767},
                            {"ushort", 2, 0, 65535},
                            {"int16", 2, -32768, 32767},
                            {"uint16", 2, 0, 65535},
                            {"int", 4, -2147483648LL, 2147483647LL},
                            {"uint", 4, 0, 4294967295LL},
                            {"int32", 4, -2147483648LL, 2147483647LL},
                            {"uint32", 4, 0, 4294967295LL}};

class SurveyFormats : public ::testing::Test {
 protected:
  std::string dir = test::tempDir("survey_formats");
};

TEST_F(SurveyFormats, PlyIntegerCoordinatesEveryTypeAndByteOrder) {
  for (const IntType& t : kPlyInts)
    for (const bool big : {false, true}) {
      // x at the type's minimum, y at its maximum, z in between; an extra uchar after z.
      const long long xs[3] = {t.lo, t.hi, (t.lo + t.hi) / 2};
      std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 2\nproperty " + t.name + " x\nproperty " + t.name + " y\nproperty " +
                      t.name + " z\nproperty uchar q\nend_header\n";
      for (int r = 0; r < 2; ++r) {
        for (long long v : xs) h += intBytes(r ? v / 3 : v, t.bytes, big);
        h += intBytes(200, 1, big);
      }
      const std::string name = std::string("i_") + t.name + (big ? "_be" : "_le") + ".ply";
      const RawCloud c = readPointCloudFile(writeFile(dir, name, h));
      ASSERT_EQ(c.points.size(), 2u) << name;
      EXPECT_EQ(c.points[0], Vec3(double(xs[0]), double(xs[1]), double(xs[2]))) << name;
      EXPECT_EQ(c.points[1], Vec3(double(xs[0] / 3), double(xs[1] / 3), double(xs[2] / 3))) << name;
    }
}

TEST_F(SurveyFormats, PlyAsciiIntegerCoordinatesAreChecked) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty int x\nproperty short y\nproperty uchar z\nend_header\n";
  const RawCloud c = readPointCloudFile(writeFile(dir, "a.ply", head + "-2147483648 -32768 255\n7 8 9\n"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Vec3(-2147483648.0, -32768.0, 255.0));
  expectIoError(writeFile(dir, "frac.ply", head + "1 2 3\n1.5 2 3\n"), "vertex 2: x '1.5' is not an integer");
  expectIoError(writeFile(dir, "range.ply", head + "1 2 3\n1 2 256\n"),
                "z '256' is not an integer of its type (0 to 255)");
}

std::string pcdHeader(const std::string& size, const std::string& type, std::size_t points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z i\nSIZE " + size + "\nTYPE " + type + "\nCOUNT 1 1 1 1\nWIDTH " +
         std::to_string(points) + "\nHEIGHT 1\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST_F(SurveyFormats, PcdBinaryDoubleAndIntegerCoordinates) {
  // Double: a UTM northing keeps its millimetres (float32 would round it to 0.5 m).
  {
    std::string b = pcdHeader("8 8 8 1", "F F F U", 1, "binary");
    for (double v : {431234.567, 5412345.678, -12.345}) {
      char raw[8];
      std::memcpy(raw, &v, 8);
      b.append(raw, 8);
    }
    b.push_back('\x07');
    const RawCloud c = readPointCloudFile(writeFile(dir, "f8.pcd", b));
    ASSERT_EQ(c.points.size(), 1u);
    EXPECT_EQ(c.points[0], Vec3(431234.567, 5412345.678, -12.345));
  }
  // Integers of each SIZE, signed and unsigned.
  for (const auto& [type, size] : std::vector<std::pair<std::string, int>>{
           {"I", 1}, {"I", 2}, {"I", 4}, {"I", 8}, {"U", 1}, {"U", 2}, {"U", 4}, {"U", 8}}) {
    const std::string s = std::to_string(size);
    std::string b = pcdHeader(s + " " + s + " " + s + " 1", type + " " + type + " " + type + " U", 1, "binary");
    const long long top = size == 8 ? (1LL << 52) : (1LL << (8 * size - (type == "I" ? 1 : 0))) - 1;
    const long long v[3] = {type == "I" ? -top - 1 : 0, top, top / 2};
    for (long long x : v) b += intBytes(x, size, false);
    b.push_back('\x01');
    const RawCloud c = readPointCloudFile(writeFile(dir, "i" + type + s + ".pcd", b));
    ASSERT_EQ(c.points.size(), 1u) << type << size;
    EXPECT_EQ(c.points[0], Vec3(double(v[0]), double(v[1]), double(v[2]))) << type << size;
  }
}

TEST_F(SurveyFormats, PcdAsciiDoubleAndInteger) {
  const RawCloud d = readPointCloudFile(writeFile(
      dir, "a8.pcd", pcdHeader("8 8 8 4", "F F F F", 2, "ascii") + "431234.567 5412345.678 -12.345 1\n1 2 3 4\n"));
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[0], Vec3(431234.567, 5412345.678, -12.345));
  const RawCloud i = readPointCloudFile(
      writeFile(dir, "ai.pcd", pcdHeader("4 2 1 4", "I I U F", 1, "ascii") + "-2147483648 -32768 255 0.5\n"));
  ASSERT_EQ(i.points.size(), 1u);
  EXPECT_EQ(i.points[0], Vec3(-2147483648.0, -32768.0, 255.0));
  // float32 ascii stays what it was: the float nearest the text.
  const RawCloud f = readPointCloudFile(
      writeFile(dir, "a4.pcd", pcdHeader("4 4 4 4", "F F F F", 1, "ascii") + "0.1 1e-3 5412345.678 0\n"));
  EXPECT_EQ(f.points.at(0), Vec3(double(0.1f), double(1e-3f), double(5412345.678f)));
  expectIoError(writeFile(dir, "af.pcd", pcdHeader("4 4 4 4", "I F F F", 1, "ascii") + "2.5 1 1 0\n"),
                "point 1: x '2.5' is not an integer of TYPE I SIZE 4");
  expectIoError(writeFile(dir, "ar.pcd", pcdHeader("4 4 1 4", "F F U F", 1, "ascii") + "1 1 -1 0\n"), "z '-1'");
}

/// LZF of `raw` as literal runs only (valid LZF: what a compressor emits for incompressible data).
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += static_cast<char>(n - 1);
    out.append(raw, i, n);
  }
  return out;
}

std::string compressedPcd(const std::string& type, const std::string& lzf, std::size_t points, std::uint32_t raw_size) {
  std::string b = pcdHeader("4 8 4 4", type, points, "binary_compressed");
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), raw_size};
  b.append(reinterpret_cast<const char*>(sizes), 8);
  return b + lzf;
}

TEST_F(SurveyFormats, PcdBinaryCompressedAnyTypeFieldByField) {
  // x float32, y float64, z int32, i float32: the body holds all x, then all y, all z, all i.
  const float xs[2] = {1.5f, -2.25f};
  const double ys[2] = {5412345.678, 17.125};
  const std::int32_t zs[2] = {-7, 12};
  const float is[2] = {0.0f, 1.0f};
  std::string raw;
  raw.append(reinterpret_cast<const char*>(xs), 8);
  raw.append(reinterpret_cast<const char*>(ys), 16);
  raw.append(reinterpret_cast<const char*>(zs), 8);
  raw.append(reinterpret_cast<const char*>(is), 8);
  const RawCloud c = readPointCloudFile(writeFile(dir, "c.pcd", compressedPcd("F F I F", lzfLiterals(raw), 2, 40)));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.format, "pcd-binary_compressed");
  EXPECT_EQ(c.points[0], Vec3(1.5, 5412345.678, -7.0));
  EXPECT_EQ(c.points[1], Vec3(-2.25, 17.125, 12.0));
  // A back reference: z (float32 here) is x again, copied from 24 bytes back (length 8 = 6 + 2).
  std::string lzf = std::string(1, char(23)) + raw.substr(0, 24);
  lzf += std::string(1, char(6 << 5)) + std::string(1, char(23));
  lzf += std::string(1, char(7)) + raw.substr(32, 8);
  const RawCloud r = readPointCloudFile(writeFile(dir, "r.pcd", compressedPcd("F F F F", lzf, 2, 40)));
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0], Vec3(1.5, 5412345.678, 1.5));
  EXPECT_EQ(r.points[1], Vec3(-2.25, 17.125, -2.25));
  // Corrupted bodies are errors naming what is wrong, never reads or writes outside the buffers.
  expectIoError(writeFile(dir, "b.pcd", compressedPcd("F F F F", std::string("\x20\x05", 2), 2, 40)),
                "corrupted binary_compressed body: a back reference points before the start");
  expectIoError(writeFile(dir, "s.pcd", compressedPcd("F F F F", lzfLiterals(raw.substr(0, 32)), 2, 40)),
                "corrupted binary_compressed body: the data ends before the uncompressed size");
  expectIoError(writeFile(dir, "l.pcd", compressedPcd("F F F F", std::string(1, char(31)) + raw.substr(0, 20), 2, 40)),
                "corrupted binary_compressed body: a literal run passes the end of the data");
  expectIoError(
      writeFile(dir, "o.pcd", compressedPcd("F F F F", lzfLiterals(raw) + lzfLiterals(raw.substr(0, 4)), 2, 40)),
      "corrupted binary_compressed body: a literal run passes the uncompressed size");
}

TEST_F(SurveyFormats, UnitsScaleFilesWithoutMetadata) {
  const std::string p = writeFile(dir, "ft.xyz", "100 200 30\n-10 0 3937\n");
  MapReadOptions o;
  o.unit_to_m = parseUnitToM("ft", "--units");
  RawCloud c = readPointCloudFile(p, o);
  EXPECT_EQ(c.unit_to_m, 0.3048);
  EXPECT_EQ(c.vertical_unit_to_m, 0.3048);  // the vertical unit follows the horizontal one
  EXPECT_EQ(c.points.at(0), Vec3(100 * 0.3048, 200 * 0.3048, 30 * 0.3048));
  EXPECT_NE(c.units_note.find("states no unit"), std::string::npos) << c.units_note;
  o.vertical_unit_to_m = parseUnitToM("us-ft", "--vertical-units");
  c = readPointCloudFile(p, o);
  EXPECT_EQ(c.vertical_unit_to_m, 1200.0 / 3937.0);
  EXPECT_EQ(c.points.at(1), Vec3(-10 * 0.3048, 0, 3937 * (1200.0 / 3937.0)));
  EXPECT_EQ(parseUnitToM(" M ", "--units"), 1.0);
  EXPECT_EQ(parseUnitToM("0.001", "--units"), 0.001);
  for (const char* bad : {"", "feet", "-1", "0", "nan", "1e400", "2x"}) {
    try {
      parseUnitToM(bad, "--units");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("--units: '"), std::string::npos) << e.what();
    }
  }
  // Without an option a file without metadata is in metres.
  c = readPointCloudFile(p);
  EXPECT_EQ(c.points.at(0), Vec3(100, 200, 30));
  EXPECT_EQ(c.unit_to_m, 1.0);
}

TEST_F(SurveyFormats, ClassRequestsOnFilesWithoutClassesAreErrors) {
  MapReadOptions o;
  o.keep_classes = parseClassList("2, 6", "--classes");
  o.classes_requested = true;
  EXPECT_EQ(o.keep_classes, (std::vector<std::uint8_t>{2, 6}));
  EXPECT_TRUE(parseClassList("none", "--drop-classes").empty());
  expectIoError(writeFile(dir, "c.xyz", "1 2 3\n"), "carry no classification", o);
  for (const char* bad : {"", "2,,3", "256", "-1", "a", "2;3"}) {
    try {
      parseClassList(bad, "--classes");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("--classes: '"), std::string::npos) << e.what();
    }
  }
}

TEST_F(SurveyFormats, TilesMergeInOrderAndADirectoryReadsItsMapFilesSorted) {
  const std::string tiles = dir + "/tiles";
  fs::create_directories(tiles);
  const std::string b = writeFile(tiles, "b.xyz", "10 0 0\n11 0 0\n");
  const std::string a = writeFile(tiles, "a.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty int y\n"
                                  "property int z\nend_header\n1 2 3\n");
  writeFile(tiles, "notes.md", "not a map");
  const std::vector<std::string> paths = expandMapPaths({tiles});
  ASSERT_EQ(paths, (std::vector<std::string>{a, b}));
  const RawCloud c = readPointCloudFiles(paths, {});
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0], Vec3(1, 2, 3));
  EXPECT_EQ(c.points[2], Vec3(11, 0, 0));
  EXPECT_EQ(c.format, "mixed");
  EXPECT_EQ(c.files, paths);
  RawCloud info;
  const MapPtr m = loadMap(paths, CleaningOptions{}, MapReadOptions{}, &info);
  EXPECT_EQ(m->size(), 3u);
  EXPECT_EQ(m->source(), a + ", " + b);
  fs::create_directories(dir + "/empty");
  try {
    expandMapPaths({dir + "/empty"});
    ADD_FAILURE() << "accepted an empty directory";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no map file"), std::string::npos) << e.what();
  }
}

TEST_F(SurveyFormats, CropKeepsExactlyThePointsInsideTheBox) {
  std::string text;
  std::vector<Vec3> all;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const Vec3 p(i * 0.5, j * 0.5, (i * j) % 7);
      all.push_back(p);
      text += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
  const std::string path = writeFile(dir, "grid.xyz", text);
  MapReadOptions o;
  const double inf = std::numeric_limits<double>::infinity();
  o.crop = Aabb(Vec3(-2.2, 1.0, -inf), Vec3(3.0, 4.1, inf));
  o.unit_to_m = 2.0;  // the box is in metres: it applies after the unit factor
  const RawCloud c = readPointCloudFile(path, o);
  std::size_t inside = 0;
  for (const Vec3& p : all) {
    const Vec3 m = 2.0 * p;
    if (m.x() >= -2.2 && m.x() <= 3.0 && m.y() >= 1.0 && m.y() <= 4.1) ++inside;
  }
  EXPECT_EQ(c.points.size(), inside);
  EXPECT_EQ(c.crop_dropped, all.size() - inside);
  for (const Vec3& p : c.points) EXPECT_TRUE(o.crop.contains(p)) << p.transpose();
  const Aabb around = cropBoxAround({Vec3(1, 2, 3), Vec3(-4, 5, 100)}, 10);
  EXPECT_EQ(around.min_m.head<2>(), Eigen::Vector2d(-14, -8));
  EXPECT_EQ(around.max_m.head<2>(), Eigen::Vector2d(11, 15));
  EXPECT_TRUE(around.contains(Vec3(0, 0, -1e9)));  // every height
  const Aabb plan = cropPlanningBox(around, 3);
  EXPECT_EQ(plan.min_m.head<2>(), Eigen::Vector2d(-11, -5));
  EXPECT_TRUE(cropPlanningBox(around, 13).empty());
}

}  // namespace

TEST_F(SurveyFormats, ATextFileInAMapDirectoryThatHoldsNoPointIsAnErrorNamingIt) {
  // A readme.txt among the tiles used to load as an empty tile without a word.
  const std::string tiles = dir + "/readme_tiles";
  fs::create_directories(tiles);
  const std::string a = writeFile(tiles, "a.xyz", "1 2 3\n4 5 6\n");
  writeFile(tiles, "notes.md", "# Survey tiles\n");  // other extensions stay ignored
  writeFile(tiles, "meta.json", "{\"crs\": \"EPSG:28992\"}\n");
  EXPECT_EQ(expandMapPaths({tiles}), (std::vector<std::string>{a}));
  // A header line and comments, but no line of numbers: not a map.
  const std::string readme = writeFile(tiles, "readme.txt", "Tiles of the 2024 survey\n# see notes.md\n");
  auto expectRefused = [&](const std::string& file, const std::string& needle) {
    try {
      const auto got = expandMapPaths({tiles});
      ADD_FAILURE() << file << " accepted among " << got.size() << " files";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_NE(what.find("not a map file? remove it from the directory or give the tiles one by one"),
                std::string::npos)
          << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  expectRefused(readme, "holds no point");
  fs::remove(readme);
  const std::string csv = writeFile(tiles, "comments.csv", "# only comments\n\n# here\n");
  expectRefused(csv, "holds no point");
  fs::remove(csv);
  const std::string empty = writeFile(tiles, "empty.xyz", "");
  expectRefused(empty, "empty file");
  fs::remove(empty);
  // Prose over several lines: the reader's own error, with the same hint.
  const std::string prose = writeFile(tiles, "about.txt", "These tiles were\nflown in May\n");
  expectRefused(prose, "line 2: expected 3 numbers x y z");
  fs::remove(prose);
  // A text tile that does hold points (after a header line and comments) is kept.
  const std::string b = writeFile(tiles, "b.txt", "x y z\n# tile b\n7 8 9\n");
  EXPECT_EQ(expandMapPaths({tiles}), (std::vector<std::string>{a, b}));
  EXPECT_EQ(readPointCloudFiles(expandMapPaths({tiles}), {}).points.size(), 3u);
}
