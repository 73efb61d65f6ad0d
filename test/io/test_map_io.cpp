// Loaders: every format, and every rejection with a message that names the file and the problem.
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/json.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/io/svg.hpp"
#include "torrt/io/files.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include "torrt/core/text.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

using namespace torrt;
namespace fs = std::filesystem;

namespace {

std::string writeFile(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string p = (fs::path(dir) / name).string();
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

std::string plyBinary(const std::vector<Vec3f>& pts, bool big_endian, long claimed = -1) {
  std::string h = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex " + std::to_string(claimed >= 0 ? claimed : long(pts.size())) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar intensity\nend_header\n";
  for (const auto& p : pts) {
    for (int a = 0; a < 3; ++a) {
      float f = p[a];
      char b[4];
      std::memcpy(b, &f, 4);
      if (big_endian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      h.append(b, 4);
    }
    h.push_back(7);
  }
  return h;
}

std::vector<Vec3f> somePoints() { return {{0, 0, 0}, {1, 2, 3}, {-4.5f, 2.25f, 10}, {100, 200, 30}}; }

void expectPoints(const RawCloud& c, const std::vector<Vec3f>& want) {
  ASSERT_EQ(c.points.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_LT((c.points[i] - want[i].cast<double>()).norm(), 1e-5) << i;
}

// The message must name the file and contain `what`.
void expectIoError(const std::string& path, const std::string& what) {
  try {
    readPointCloudFile(path);
    FAIL() << "no error for " << path;
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

class MapIo : public ::testing::Test {
 protected:
  std::string dir = test::tempDir("io");
};

}  // namespace

TEST_F(MapIo, PlyBinaryLittleAndBigEndian) {
  expectPoints(readPointCloudFile(writeFile(dir, "le.ply", plyBinary(somePoints(), false))), somePoints());
  expectPoints(readPointCloudFile(writeFile(dir, "be.ply", plyBinary(somePoints(), true))), somePoints());
}

TEST_F(MapIo, PlyAscii) {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : somePoints())
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  const RawCloud c = readPointCloudFile(writeFile(dir, "a.PLY", s));
  expectPoints(c, somePoints());
  EXPECT_EQ(c.format, "ply-ascii");
}

TEST_F(MapIo, PcdAsciiAndBinary) {
  std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";
  std::string ascii = head + "DATA ascii\n";
  for (const auto& p : somePoints())
    ascii += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  expectPoints(readPointCloudFile(writeFile(dir, "a.pcd", ascii)), somePoints());
  std::string bin = head + "DATA binary\n";
  for (const auto& p : somePoints()) bin.append(reinterpret_cast<const char*>(p.data()), 12);
  expectPoints(readPointCloudFile(writeFile(dir, "b.pcd", bin)), somePoints());
}

TEST_F(MapIo, PcdBinaryCompressedRealMap) {
  TORRT_REQUIRE_REAL_MAPS();
  const RawCloud c = readPointCloudFile(test::dataFile("CSite3_orig-utm.pcd"));
  EXPECT_EQ(c.format, "pcd-binary_compressed");
  EXPECT_EQ(c.points.size() + c.non_finite_dropped, 377028u);
}

TEST_F(MapIo, XyzVariants) {
  expectPoints(readPointCloudFile(writeFile(dir, "w.xyz", "0 0 0\n1\t2 3\n-4.5 2.25 10 99\n100 200 30\n")),
               somePoints());
  expectPoints(
      readPointCloudFile(writeFile(dir, "c.csv", "x,y,z\n0,0,0\n1,2,3\n# comment\n-4.5,2.25,10\n\n100,200,30\r\n")),
      somePoints());
}

// Decimal commas would be read as other numbers ("0,50;0,00;0,00" as 0, 50, 0): refused, saying so.
TEST_F(MapIo, DecimalCommasAreRefusedSayingSo) {
  const std::pair<const char*, const char*> cases[] = {
      {"sc.csv", "x;y;z\n0,50;0,00;0,00\n1,5;2,5;3,0\n"},
      {"ws.xyz", "0,5 0,0 0,0\n1,5 2,5 3,0\n"},
      {"cc.csv", "0,50,0,00,0,00\n"},
      {"neg.txt", "1,25,-0,05,3\n"},
  };
  for (const auto& [name, text] : cases) {
    try {
      readPointCloudFile(writeFile(dir, name, text));
      ADD_FAILURE() << name << " was read";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("decimal commas"), std::string::npos) << what;
      EXPECT_NE(what.find(name), std::string::npos) << what;
      EXPECT_NE(what.find("line "), std::string::npos) << what;
    }
  }
  // Commas as separators, with or without spaces, and decimal points stay fine.
  expectPoints(readPointCloudFile(writeFile(dir, "ok.csv", "0, 0, 0\n1.0, 2.0, 3.0\n-4.5,2.25,10\n100,200,30\n")),
               somePoints());
  expectPoints(readPointCloudFile(writeFile(dir, "ok.txt", "0;0;0\n1;2;3\n-4.5;2.25;10\n100;200;30\n")), somePoints());
}

// A vertex list property in ASCII PLY is read past (its count says how many values follow); a row
// that does not fit says what the properties need. A UTF-8 BOM before a text map is skipped.
TEST_F(MapIo, PlyAsciiVertexListsAndTextBom) {
  const RawCloud c = readPointCloudFile(writeFile(dir, "l.ply",
                                                  "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                  "property list uchar int n\nproperty float y\nproperty float z\n"
                                                  "end_header\n1 2 7 7 2 3\n4 0 5 6\n"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Vec3(1, 2, 3));
  EXPECT_EQ(c.points[1], Vec3(4, 5, 6));
  expectIoError(writeFile(dir, "l2.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nproperty list uchar int n\nend_header\n0 0 0 3 1 2\n"),
                "line 9: 6 values, but the vertex properties (x, y, z, list n) with this row's list counts need 7");
  expectIoError(writeFile(dir, "l3.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nproperty list uchar int n\nend_header\n"),
                "read in ASCII PLY only");
  expectPoints(readPointCloudFile(writeFile(dir, "bom.xyz",
                                            "\xEF\xBB\xBF"
                                            "0 0 0\n1 2 3\n-4.5 2.25 10\n100 200 30\n")),
               somePoints());
  EXPECT_EQ(printableExcerpt("\xEF\xBB\xBFkey\x01"), "<UTF-8 BOM>key?");
}

TEST_F(MapIo, NonFiniteDroppedAndCounted) {
  const RawCloud c = readPointCloudFile(writeFile(dir, "n.xyz", "0 0 0\nnan 1 2\n1 2 3\ninf 0 0\n1e999 0 0\n"));
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.non_finite_dropped, 3u);
  std::vector<Vec3f> pts = somePoints();
  pts[1].x() = std::nanf("");
  const RawCloud p = readPointCloudFile(writeFile(dir, "n.ply", plyBinary(pts, false)));
  EXPECT_EQ(p.points.size(), 3u);
  EXPECT_EQ(p.non_finite_dropped, 1u);
}

TEST_F(MapIo, Rejections) {
  expectIoError((fs::path(dir) / "missing.ply").string(), "no such file");
  expectIoError(dir, "is a directory");
  // A named pipe is refused at once, not waited on for a writer.
  const std::string fifo = (fs::path(dir) / "pipe.ply").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectIoError(fifo, "is not a regular file");
  expectIoError(writeFile(dir, "m.obj", "v 1 2 3\n"), "unknown extension");
  expectIoError(writeFile(dir, "e.ply", ""), "empty file");
  const std::string full = plyBinary(somePoints(), false);
  expectIoError(writeFile(dir, "t.ply", full.substr(0, full.size() - 5)), "truncated");
  expectIoError(writeFile(dir, "huge.ply", plyBinary(somePoints(), false, 1000000000000L)), "vertex");
  expectIoError(writeFile(dir, "nohdr.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"), "end_header");
  expectIoError(
      writeFile(dir, "noz.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"),
      "'z'");
  expectIoError(writeFile(dir, "garbage.ply", std::string("\x7f\x45LF\x01\x02\x03", 7)), "not a PLY file");
  expectIoError(writeFile(dir, "bad.xyz", "1 2 3\n4 five 6\n"), "line 2");
  expectIoError(writeFile(dir, "bad2.xyz", "1 2 3\n4 5 6 abc\n"), "non-numeric");
  const std::string pcd_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\nPOINTS 1000\nDATA "
      "binary\n";
  expectIoError(writeFile(dir, "t.pcd", pcd_head + std::string(100, '\0')), "truncated");
  expectIoError(writeFile(dir, "huge.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000000\n"
                          "HEIGHT 1\nPOINTS 1000000000000\nDATA ascii\n1 2 3\n"),
                "POINTS");
  expectIoError(writeFile(dir, "nox.pcd",
                          "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                          "POINTS 1\nDATA ascii\n1 2 3\n"),
                "'x'");
  expectIoError(writeFile(dir, "short.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                          "POINTS 3\nDATA ascii\n1 2 3\n"),
                "truncated");
}

TEST_F(MapIo, NonNumericAsciiBodiesAreRejected) {
  expectIoError(writeFile(dir, "nn.ply",
                          "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 abc\n4 5 6\n"),
                "line 8: 'abc' is not a number");
  expectIoError(writeFile(dir, "few.ply",
                          "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2\n4 5 6\n"),
                "2 values, header declares 3");
  expectIoError(writeFile(dir, "nn.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                          "POINTS 2\nDATA ascii\n1 2 3\n4 x 6\n"),
                "'x' is not a number (field y)");
  // nan is a number here: it is dropped and counted, not an error.
  const RawCloud c =
      readPointCloudFile(writeFile(dir, "nan.pcd",
                                   "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                   "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\nnan nan nan\n"));
  EXPECT_EQ(c.points.size(), 1u);
  EXPECT_EQ(c.non_finite_dropped, 1u);
}

TEST_F(MapIo, FuzzCrashersAreCleanErrors) {
  // fuzz_map_loader found PCL reading past a 1-byte "float" field (PCD with SIZE 1 and no TYPE).
  expectIoError(writeFile(dir, "size1.pcd",
                          "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE  1 1 1\nWIDTH 2\nHEIGHT 1\n"
                          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n"),
                "TYPE");
  expectIoError(writeFile(dir, "u8.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 1 1 1\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                          "POINTS 1\nDATA ascii\n1 2 3\n"),
                "field 'x' has TYPE 'F' with SIZE '1'");
  // ... and PCL's header parser dereferencing null on NUL bytes and repeated keywords.
  for (const char* seed : {"regress_pcd_header_nul", "regress_pcd_size1"}) {
    const std::string bytes = readTextFile(std::string(TORRT_SOURCE_DIR) + "/fuzz/corpus/map/" + seed);
    expectIoError(writeFile(dir, std::string(seed) + ".pcd", bytes.substr(1)), "header");
  }
  expectIoError(writeFile(dir, "rep.pcd",
                          "VERSION 0.7\nFIELDS x y z\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                "FIELDS repeated");
  expectIoError(writeFile(dir, "vp.pcd",
                          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                          "VIEWPOINT 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                "VIEWPOINT");
  // ... and PCL's binary reader crashing (SEGV) on a well-formed 2-point body holding newline
  // bytes: torrt reads binary PCD bodies itself, from the validated layout.
  {
    const std::string bytes =
        readTextFile(std::string(TORRT_SOURCE_DIR) + "/fuzz/corpus/map/regress_pcd_binary_newlines");
    const RawCloud c = readPointCloudFile(writeFile(dir, "nl.pcd", bytes.substr(1)));
    EXPECT_EQ(c.format, "pcd-binary");
    EXPECT_EQ(c.points.size() + c.non_finite_dropped, 2u);
  }
  // Coordinates PCL would silently read as 0 are read by torrt (test/io/survey_formats_test.cpp).
  EXPECT_EQ(readPointCloudFile(writeFile(dir, "d.pcd",
                                         "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
                                         "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"))
                .points.at(0),
            Vec3(1, 2, 3));
  EXPECT_EQ(readPointCloudFile(writeFile(dir, "i.ply",
                                         "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\n"
                                         "property int y\nproperty int z\nend_header\n1 2 3\n"))
                .points.at(0),
            Vec3(1, 2, 3));
}

// Double coordinates (what --export-map writes for maps with an offset) keep UTM precision, in
// ASCII and in both byte orders.
TEST_F(MapIo, PlyDoubleCoordinates) {
  const RawCloud a = readPointCloudFile(writeFile(dir, "d.ply",
                                                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"
                                                  "property double y\nproperty float z\nend_header\n"
                                                  "480000.123456 5426000.654321 2.5\n"));
  ASSERT_EQ(a.points.size(), 1u);
  EXPECT_EQ(a.points[0], Vec3(480000.123456, 5426000.654321, 2.5));
  for (const bool big : {false, true}) {
    std::string bytes = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    for (const double v : {480000.123456, 5426000.654321, -3.25}) {
      char b[8];
      std::memcpy(b, &v, 8);
      if (big) std::reverse(b, b + 8);
      bytes.append(b, 8);
    }
    const RawCloud c = readPointCloudFile(writeFile(dir, big ? "be.ply" : "le.ply", bytes));
    ASSERT_EQ(c.points.size(), 1u);
    EXPECT_EQ(c.points[0], Vec3(480000.123456, 5426000.654321, -3.25)) << big;
  }
}

TEST_F(MapIo, ExtremeCoordinatesAreAMapError) {
  try {
    loadMap(writeFile(dir, "far.xyz", "1e300 1e300 1e300\n0 0 0\n1 1 1\n"));
    FAIL();
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("extreme coordinates"), std::string::npos) << e.what();
  }
}

TEST_F(MapIo, OnlyNonFiniteIsAMapError) {
  const std::string p = writeFile(dir, "nan.xyz", "nan nan nan\ninf 1 1\n");
  EXPECT_THROW(loadMap(p), MapError);
}

TEST_F(MapIo, Warframe3dmap) {
  const RawCloud c = readPointCloudFile(writeFile(dir, "w.3dmap", "voxel 10 10 10\n1 2 3\n4 5 6\n"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Vec3(4, 5, 6));
  ASSERT_TRUE(c.declared_bounds.has_value());  // the declared grid, not the blocked voxels' box
  EXPECT_EQ(c.declared_bounds->min_m, Vec3(0, 0, 0));
  EXPECT_EQ(c.declared_bounds->max_m, Vec3(9, 9, 9));
  const RawCloud ply_like = readPointCloudFile(writeFile(dir, "w.xyz", "1 2 3\n4 5 6\n"));
  EXPECT_FALSE(ply_like.declared_bounds.has_value());
  expectIoError(writeFile(dir, "w2.3dmap", "voxel 10 10 10\n1 2 30\n"), "outside the grid");
}

TEST_F(MapIo, EveryRealMapLoads) {
  TORRT_REQUIRE_REAL_MAPS();
  for (const char* f : {"ahn3_delft_merged.ply", "TO_core_last_zoom.ply", "CSite3_orig-utm.pcd", "CSite1_red1-utm.pcd",
                        "autzen_trim.ply", "warframe/A1.3dmap", "warframe/BC1.3dmap", "warframe/DA1.3dmap",
                        "warframe/Complex.3dmap", "warframe/Simple.3dmap"}) {
    const MapPtr m = loadMap(test::dataFile(f));
    EXPECT_GT(m->size(), 500u) << f;
  }
}

TEST_F(MapIo, OutputSetWritesAllOrNothing) {
  OutputSet out((fs::path(dir) / "o").string());
  out.add("a.txt", "hello");
  out.add("b.txt", "world");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "o" / "a.txt"));
  out.commit();
  EXPECT_EQ(readTextFile((fs::path(dir) / "o" / "b.txt").string()), "world");
  OutputSet bad(writeFile(dir, "afile", "x"));  // a file where the directory should be
  bad.add("c.txt", "x");
  EXPECT_THROW(bad.commit(), IoError);
}

TEST_F(MapIo, OutputSetLargeFilesWrittenMeanwhileAppearOnlyOnCommit) {
  // Files of a MiB and more go to their temporaries on threads of their own when the folder
  // exists: until commit() the folder holds the old outputs only, and a set dropped without
  // commit() leaves nothing behind.
  const fs::path o = fs::path(dir) / "large";
  fs::create_directories(o);
  writeFile(o.string(), "big.bin", "old");
  std::string big(3u << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7 % 251);
  {
    OutputSet dropped(o.string());
    dropped.add("big.bin", big);
    dropped.add("other.bin", big);
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(o)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"big.bin"});
  EXPECT_EQ(readTextFile((o / "big.bin").string()), "old");
  OutputSet out(o.string());
  out.add("big.bin", big);
  out.add("small.txt", "s");
  EXPECT_EQ(readTextFile((o / "big.bin").string()), "old");
  out.commit();
  EXPECT_EQ(readTextFile((o / "big.bin").string()), big);
  EXPECT_EQ(readTextFile((o / "small.txt").string()), "s");
  EXPECT_EQ(std::distance(fs::directory_iterator(o), fs::directory_iterator()), 2);
}

TEST_F(MapIo, OutputSetMakesANewFolderForLargeFilesAndRemovesItIfDropped) {
  // A large file is written meanwhile into a folder that did not exist: the set makes it (and
  // its missing parent), and a set dropped without commit() removes both again; a committed set
  // keeps them with the outputs. A parent that existed before stays.
  const fs::path parent = fs::path(dir) / "new_parent", o = parent / "out";
  const std::string big(2u << 20, 'x');
  {
    OutputSet dropped(o.string());
    dropped.add("big.bin", big);
    dropped.add("small.txt", "s");
  }
  EXPECT_FALSE(fs::exists(parent));
  fs::create_directories(parent);
  {
    OutputSet dropped(o.string());
    dropped.add("big.bin", big);
  }
  EXPECT_FALSE(fs::exists(o));
  EXPECT_TRUE(fs::is_directory(parent));
  OutputSet out(o.string());
  out.add("big.bin", big);
  out.add("small.txt", "s");
  out.commit();
  EXPECT_EQ(readTextFile((o / "big.bin").string()), big);
  EXPECT_EQ(std::distance(fs::directory_iterator(o), fs::directory_iterator()), 2);
}

TEST(Json, OrderedDeterministicAndEscaped) {
  Json j = Json::object();
  j.set("b", 1).set("a", 0.1).set("s", "q\"\n").set("nan", std::nan("")).set("v", Json::array({1.5, 2.0}));
  EXPECT_EQ(j.dump(),
            "{\n  \"b\": 1,\n  \"a\": 0.1,\n  \"s\": \"q\\\"\\n\",\n  \"nan\": null,\n  \"v\": [1.5, 2]\n}\n");
}

TEST_F(MapIo, PlyElementsBeforeTheVerticesAreSkipped) {
  // Binary: a face element with list properties first, then vertices with extra properties
  // around x, y, z. The coordinates are the stored floats, bit for bit.
  auto put = [](std::string& s, const void* p, std::size_t n, bool big) {
    std::string b(static_cast<const char*>(p), n);
    if (big) std::reverse(b.begin(), b.end());
    s += b;
  };
  for (bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement face 2\nproperty list uchar int vertex_indices\nproperty uchar flag\n"
                    "element vertex 2\nproperty ushort id\nproperty float x\nproperty float y\nproperty int q\n"
                    "property float z\nend_header\n";
    const unsigned char three = 3, one = 1, flag = 9;
    const int idx[3] = {0, 1, 1};
    put(s, &three, 1, big);
    for (int i : idx) put(s, &i, 4, big);
    put(s, &flag, 1, big);
    put(s, &one, 1, big);
    put(s, &idx[0], 4, big);
    put(s, &flag, 1, big);
    for (const Vec3f& p : {Vec3f(1.1f, -2.2f, 3.3f), Vec3f(1e7f, 0.1f, -0.0f)}) {
      const unsigned short id = 5;
      const int q = -1;
      put(s, &id, 2, big);
      put(s, &p.x(), 4, big);
      put(s, &p.y(), 4, big);
      put(s, &q, 4, big);
      put(s, &p.z(), 4, big);
    }
    const RawCloud c = readPointCloudFile(writeFile(dir, big ? "faces_be.ply" : "faces_le.ply", s));
    ASSERT_EQ(c.points.size(), 2u);
    EXPECT_EQ(c.points[0], Vec3f(1.1f, -2.2f, 3.3f).cast<double>());
    EXPECT_EQ(c.points[1], Vec3f(1e7f, 0.1f, -0.0f).cast<double>());
    // A list count that runs past the end of the file is a truncation, not a read past it.
    std::string cut = s;
    cut[cut.find("end_header\n") + 11] = static_cast<char>(200);
    expectIoError(writeFile(dir, "cut.ply", cut.substr(0, cut.size() - 30)), "truncated");
  }
  // ASCII: the rows of earlier elements are skipped; values are correctly rounded floats.
  const RawCloud a = readPointCloudFile(writeFile(
      dir, "faces.ply",
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nelement vertex 2\nproperty uchar r\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 1\n\n7 0.1 +2.5e3 -1e-3\n8 1e50 1 2\n"));
  ASSERT_EQ(a.points.size(), 1u);
  EXPECT_EQ(a.points[0], Vec3f(0.1f, 2.5e3f, -1e-3f).cast<double>());
  EXPECT_EQ(a.non_finite_dropped, 1u);  // 1e50 is beyond float: +inf, dropped and counted
  // A vertex list property (here empty) is read past in ASCII (MapIo.PlyAsciiVertexListsAndTextBom).
  const RawCloud vl = readPointCloudFile(
      writeFile(dir, "vlist.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                "property float y\nproperty float z\nproperty list uchar int n\nend_header\n1 2 3 0\n"));
  ASSERT_EQ(vl.points.size(), 1u);
  EXPECT_EQ(vl.points[0], Vec3(1, 2, 3));
}

TEST_F(MapIo, LoadMapReportsTheFormat) {
  RawCloud info;
  const MapPtr m = loadMap(writeFile(dir, "fmt.ply", plyBinary(somePoints(), true)), CleaningOptions{}, &info);
  EXPECT_EQ(info.format, "ply-binary_big_endian");
  EXPECT_TRUE(info.points.empty());  // the points went into the map
  EXPECT_EQ(info.unit_to_m, 1.0);
  EXPECT_EQ(m->size(), somePoints().size());
  loadMap(writeFile(dir, "fmt.xyz", "1 2 3\n4 5 6\n"), CleaningOptions{}, &info);
  EXPECT_EQ(info.format, "xyz");
}

TEST_F(MapIo, LazIsRefusedWithHowToDecompress) {
  try {
    readPointCloudFile(writeFile(dir, "scan.laz", "LASF"));
    FAIL() << "a .laz file was read";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scan.laz"), std::string::npos) << m;
    EXPECT_NE(m.find("laszip"), std::string::npos) << m;
  }
}

TEST(Svg, LogBarChartSpansWholeDecadesAndMarksMissingBars) {
  SvgBarChartOptions o;
  o.title = "t <1>";
  o.unit = "ms";
  const std::string svg =
      svgLogBarChart({{"a", 3.0, "#111111"}, {"b", 250.0, "#222222"}, {"c", std::nan(""), "#333333"}}, o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find(">1 ms<"), std::string::npos);     // the axis starts at the decade below 3
  EXPECT_NE(svg.find(">1000 ms<"), std::string::npos);  // and ends at the one above 250
  EXPECT_EQ(svg.find(">10000 ms<"), std::string::npos);
  EXPECT_NE(svg.find(">250<"), std::string::npos);
  EXPECT_NE(svg.find(">no solution<"), std::string::npos);
  EXPECT_NE(svg.find("t &lt;1&gt;"), std::string::npos);  // text is escaped
}

TEST_F(MapIo, PlyDoubleCoordinatesKeepTheirPrecision) {
  // UTM-sized values that float would round to 0.5 m.
  const double x = 630251.123456789, y = 4834502.987654321, z = -12.0000001;
  const RawCloud a = readPointCloudFile(writeFile(dir, "d.ply",
                                                  "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                  "property double x\nproperty float y\nproperty double z\n"
                                                  "end_header\n630251.123456789 4834502.987654321 -12.0000001\n"));
  ASSERT_EQ(a.points.size(), 1u);
  EXPECT_EQ(a.points[0].x(), x);
  EXPECT_EQ(a.points[0].y(), static_cast<double>(static_cast<float>(y)));  // declared float: read as float
  EXPECT_EQ(a.points[0].z(), z);
  for (const bool big : {false, true}) {
    std::string h =
        std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\nelement vertex 1\nproperty uchar c\nproperty double x\nproperty double y\nproperty double z\n"
        "end_header\n";
    h.push_back(9);
    for (const double v : {x, y, z}) {
      char b[8];
      std::memcpy(b, &v, 8);
      if (big) std::reverse(b, b + 8);
      h.append(b, 8);
    }
    const RawCloud c = readPointCloudFile(writeFile(dir, big ? "be.ply" : "le.ply", h));
    ASSERT_EQ(c.points.size(), 1u);
    EXPECT_EQ(c.points[0], Vec3(x, y, z)) << (big ? "big" : "little") << " endian";
  }
}

TEST_F(MapIo, ScenePlyOfALocalMapIsFloatAndExact) {
  // No offset: the map's float points are its file coordinates, and scene.ply keeps them as float.
  std::vector<Vec3> pts;
  for (int i = 0; i < 40; ++i) pts.emplace_back(12.5 + 0.37 * i + 0.001 * (i % 7), 48.0 + 0.53 * i, 6.25 + 0.01 * i);
  const MapPtr map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "local");
  ASSERT_TRUE(map->offset().isZero());
  const Path path = {Vec3(13.1, 49.2, 20.0), Vec3(20.7, 60.3, 25.0)};
  const std::string ply = scenePly(*map, {ColoredPath{path, 255, 60, 60}}, 1.0);
  EXPECT_NE(ply.find("comment x, y, z are float, in the map file's frame"), std::string::npos);
  EXPECT_NE(ply.find("property float x\nproperty float y\nproperty float z\nproperty uchar red"), std::string::npos);
  const RawCloud back = readPointCloudFile(writeFile(dir, "scene_local.ply", ply));
  ASSERT_GE(back.points.size(), map->size() + 2);
  for (std::size_t i = 0; i < map->size(); ++i)
    EXPECT_EQ(back.points[i], map->points()[i].cast<double>()) << "map point " << i;
  EXPECT_EQ(back.points[map->size()], path.front().cast<float>().cast<double>());
  EXPECT_LT((back.points.back() - path.back()).norm(), 1e-5);
}

TEST_F(MapIo, ScenePlyRoundTripsInTheFileFrame) {
  // A map in absolute UTM-like coordinates: the map shifts it to a local frame internally.
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i)
    pts.emplace_back(630250.0 + 0.37 * i + 0.001 * (i % 7), 4834500.0 + 0.53 * i, 76.25 + 0.01 * i);
  const MapPtr map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "utm");
  ASSERT_FALSE(map->offset().isZero());
  const Path path = {map->toLocal(Vec3(630251.0, 4834501.0, 90.0)), map->toLocal(Vec3(630255.0, 4834509.0, 95.0))};
  const std::string ply = scenePly(*map, {ColoredPath{path, 255, 60, 60}}, 1.0);
  // The header states the frame and nothing is to be added.
  EXPECT_NE(ply.find("comment x, y, z are double, in the map file's frame"), std::string::npos);
  EXPECT_EQ(ply.find("offset_xyz"), std::string::npos);
  const RawCloud back = readPointCloudFile(writeFile(dir, "scene.ply", ply));
  ASSERT_GE(back.points.size(), map->size() + 2);
  // Map points come back where the map has them in the file frame (float local + offset, exactly).
  double worst = 0.0;
  for (std::size_t i = 0; i < map->size(); ++i)
    worst = std::max(worst, (back.points[i] - map->toFile(map->points()[i].cast<double>())).cwiseAbs().maxCoeff());
  EXPECT_EQ(worst, 0.0);
  // ... and within a millimetre of the input (float local coordinates near a round offset).
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool found = false;
    for (std::size_t k = 0; k < map->size() && !found; ++k) found = (back.points[k] - pts[i]).norm() < 1e-3;
    EXPECT_TRUE(found) << "input point " << i << " not within 1 mm in scene.ply";
  }
  // The path's ends, in the file frame.
  EXPECT_LT((back.points[map->size()] - Vec3(630251.0, 4834501.0, 90.0)).norm(), 1e-9);
  EXPECT_LT((back.points.back() - Vec3(630255.0, 4834509.0, 95.0)).norm(), 1e-9);
}
