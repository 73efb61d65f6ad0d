// PLY files that carry a per-point classification (PDAL's `classification`, CloudCompare's
// `scalar_Classification`) are filtered by class as LAS files are: --classes / --drop-classes, and
// noise 7 and 18 dropped by default, with what was kept and dropped recorded. The files are
// written here (ascii and binary little-endian); the expected points are the ones the test wrote,
// chosen by their class here. The real AHN3 map is checked against its own classification
// column, read by the test.
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/io/report_json.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace torrt;
namespace fs = std::filesystem;

namespace {

struct ClassedPoint {
  Vec3 p;
  int cls;
};

/// Points with integer coordinates (exact in float and text) and classes 0..26, noise among them.
std::vector<ClassedPoint> samplePoints() {
  const int classes[] = {1, 2, 2, 7, 6, 18, 2, 9, 7, 26, 1, 0, 2};
  std::vector<ClassedPoint> pts;
  for (std::size_t i = 0; i < std::size(classes); ++i)
    pts.push_back(
        {Vec3(static_cast<double>(i), 2.0 * static_cast<double>(i) + 1.0, 10.0 - static_cast<double>(i)), classes[i]});
  return pts;
}

/// The points a filter keeps: keep (empty: all) and not in drop, in file order.
std::vector<Vec3> keptPoints(const std::vector<ClassedPoint>& pts, const std::vector<int>& keep,
                             const std::vector<int>& drop) {
  std::vector<Vec3> out;
  for (const auto& q : pts) {
    const bool k = keep.empty() || std::find(keep.begin(), keep.end(), q.cls) != keep.end();
    if (k && std::find(drop.begin(), drop.end(), q.cls) == drop.end()) out.push_back(q.p);
  }
  return out;
}

std::string header(const std::string& format, std::size_t n, const std::string& class_prop) {
  return "ply\nformat " + format + " 1.0\ncomment written by ply_classes_test\nelement vertex " + std::to_string(n) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty ushort intensity\n" + class_prop +
         "\nproperty uchar red\nend_header\n";
}

/// An ASCII PLY of the points with the class property `class_prop` ("property uchar classification").
std::string asciiPly(const std::vector<ClassedPoint>& pts,
                     const std::string& class_prop = "property uchar classification") {
  std::ostringstream s;
  s << header("ascii", pts.size(), class_prop);
  for (std::size_t i = 0; i < pts.size(); ++i)
    s << pts[i].p.x() << " " << pts[i].p.y() << " " << pts[i].p.z() << " " << 100 + i << " " << pts[i].cls << " 7\n";
  return s.str();
}

/// The same as binary little-endian, the class a uchar (or a float with `float_class`).
std::string binaryPly(const std::vector<ClassedPoint>& pts,
                      const std::string& class_prop = "property uchar classification", bool float_class = false) {
  std::string s = header("binary_little_endian", pts.size(), class_prop);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float v[3] = {static_cast<float>(pts[i].p.x()), static_cast<float>(pts[i].p.y()),
                        static_cast<float>(pts[i].p.z())};
    s.append(reinterpret_cast<const char*>(v), 12);
    const std::uint16_t intensity = static_cast<std::uint16_t>(100 + i);
    s.append(reinterpret_cast<const char*>(&intensity), 2);
    if (float_class) {
      const float c = static_cast<float>(pts[i].cls);
      s.append(reinterpret_cast<const char*>(&c), 4);
    } else {
      s.push_back(static_cast<char>(pts[i].cls));
    }
    s.push_back(static_cast<char>(7));  // red
  }
  return s;
}

class PlyClasses : public ::testing::Test {
 protected:
  std::string dir = test::tempDir("ply_classes");
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = (fs::path(dir) / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
};

MapReadOptions keepOnly(std::vector<std::uint8_t> keep) {
  MapReadOptions o;
  o.keep_classes = std::move(keep);
  o.classes_requested = true;
  return o;
}

void expectPoints(const RawCloud& c, const std::vector<Vec3>& want, const std::string& what) {
  ASSERT_EQ(c.points.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(c.points[i], want[i]) << what << " point " << i;
}

}  // namespace

TEST_F(PlyClasses, AsciiAndBinaryPlyFilterByClassAsLasDoes) {
  const auto pts = samplePoints();
  for (const bool binary : {false, true}) {
    const std::string path = write(binary ? "b.ply" : "a.ply", binary ? binaryPly(pts) : asciiPly(pts));
    const std::string what = binary ? "binary" : "ascii";
    // Default: noise 7 and 18 dropped, as for LAS, and recorded.
    const RawCloud def = readPointCloudFile(path);
    expectPoints(def, keptPoints(pts, {}, {7, 18}), what + " default");
    EXPECT_EQ(def.class_dropped, pts.size() - keptPoints(pts, {}, {7, 18}).size()) << what;
    EXPECT_FALSE(def.classes_requested);
    EXPECT_NE(def.classes_note.find("dropped {7: 2, 18: 1}"), std::string::npos) << def.classes_note;
    EXPECT_NE(def.classes_note.find("kept classes {0: 1, 1: 2, 2: 4, 6: 1, 9: 1, 26: 1}"), std::string::npos)
        << def.classes_note;
    EXPECT_NE(def.classes_note.find("dropped by default"), std::string::npos) << def.classes_note;
    // --classes 2: the class-2 points only.
    const RawCloud two = readPointCloudFile(path, keepOnly({2}));
    expectPoints(two, keptPoints(pts, {2}, {7, 18}), what + " classes 2");
    EXPECT_TRUE(two.classes_requested);
    EXPECT_EQ(two.class_dropped, pts.size() - 4);
    EXPECT_NE(two.classes_note.find("kept classes {2: 4}"), std::string::npos) << two.classes_note;
    EXPECT_NE(two.classes_note.find("as requested"), std::string::npos) << two.classes_note;
    // --drop-classes 1,26 (the noise default replaced): noise kept, 1 and 26 gone.
    MapReadOptions drop;
    drop.drop_classes = {1, 26};
    drop.classes_requested = true;
    expectPoints(readPointCloudFile(path, drop), keptPoints(pts, {}, {1, 26}), what + " drop 1,26");
    // --drop-classes none: every point.
    MapReadOptions none;
    none.drop_classes = {};
    none.classes_requested = true;
    const RawCloud all = readPointCloudFile(path, none);
    expectPoints(all, keptPoints(pts, {}, {}), what + " drop none");
    EXPECT_EQ(all.class_dropped, 0u);
    // The map read for planning (the two-pass local reader) keeps the same points, and the
    // report records the classes as for LAS.
    RawCloud info;
    const MapPtr m = loadMap({path}, CleaningOptions{}, keepOnly({2, 6}), &info);
    EXPECT_EQ(m->size(), keptPoints(pts, {2, 6}, {7, 18}).size()) << what;
    EXPECT_EQ(info.class_dropped, pts.size() - m->size());
    const std::string j = toJson(info).dump();
    EXPECT_NE(j.find("\"classes_note\""), std::string::npos) << j;
    EXPECT_NE(j.find("\"class_dropped\": " + std::to_string(info.class_dropped)), std::string::npos) << j;
    EXPECT_NE(j.find("\"classes_requested\": true"), std::string::npos) << j;
  }
}

TEST_F(PlyClasses, ClassPropertyNamesTypesAndBadValues) {
  const auto pts = samplePoints();
  const auto want = keptPoints(pts, {2}, {});
  // PDAL's sized type names, and CloudCompare's float scalar field.
  expectPoints(readPointCloudFile(write("u8.ply", binaryPly(pts, "property uint8 classification")), keepOnly({2})),
               want, "uint8");
  expectPoints(
      readPointCloudFile(write("cc.ply", binaryPly(pts, "property float scalar_Classification", true)), keepOnly({2})),
      want, "CloudCompare float");
  expectPoints(
      readPointCloudFile(write("cc.txt.ply", asciiPly(pts, "property float scalar_Classification")), keepOnly({2})),
      want, "CloudCompare ascii");
  expectPoints(readPointCloudFile(write("int.ply", asciiPly(pts, "property int Classification")), keepOnly({2})), want,
               "int");
  // A value that is no class code is an error naming the file, the vertex and the value.
  auto bad = pts;
  bad[4].cls = 300;
  const std::string b = write("bad.ply", asciiPly(bad, "property ushort classification"));
  try {
    readPointCloudFile(b);
    ADD_FAILURE() << "accepted class 300";
  } catch (const IoError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.ply: vertex 5: classification '300' is not a class code 0-255"), std::string::npos) << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
  bad[4].cls = -1;
  const std::string n = write("neg.ply", asciiPly(bad, "property short classification"));
  EXPECT_THROW(readPointCloudFile(n), IoError);
  // A row of a dropped class is checked all the same: an int coordinate of 1.5 is refused.
  const std::string d = write("dropped.ply",
                              "ply\nformat ascii 1.0\nelement vertex 2\nproperty int x\nproperty int y\n"
                              "property int z\nproperty uchar classification\nend_header\n1 2 3 2\n1.5 2 3 7\n");
  try {
    readPointCloudFile(d);
    ADD_FAILURE() << "accepted x 1.5 of type int";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 2: x '1.5' is not an integer"), std::string::npos) << e.what();
  }
}

TEST_F(PlyClasses, APlyWithoutClassificationKeepsEveryPointAndRefusesAClassRequest) {
  const std::string path =
      write("plain.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "property uchar label\nend_header\n0 0 0 7\n1 0 0 18\n2 0 0 2\n");
  const RawCloud c = readPointCloudFile(path);
  EXPECT_EQ(c.points.size(), 3u);  // `label` is no ASPRS class: nothing dropped
  EXPECT_TRUE(c.classes_note.empty()) << c.classes_note;
  EXPECT_EQ(toJson(c).dump().find("classes_note"), std::string::npos);
  try {
    readPointCloudFile(path, keepOnly({2}));
    ADD_FAILURE() << "accepted a class request";
  } catch (const IoError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(path + ": a class filter was requested, but this PLY file has no vertex property 'classification' "
                            "(vertex properties: x, y, z, label)"),
              std::string::npos)
        << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
}

TEST_F(PlyClasses, TilesWithAndWithoutClassesSayWhichAreUnfiltered) {
  const auto pts = samplePoints();
  const std::string a = write("a.ply", binaryPly(pts));
  const std::string b = write("b.xyz", "100 0 0\n101 0 0\n");
  const RawCloud c = readPointCloudFiles({a, b}, MapReadOptions{});
  EXPECT_EQ(c.points.size(), keptPoints(pts, {}, {7, 18}).size() + 2);
  EXPECT_NE(c.classes_note.find("1 of 2 files carry no classification"), std::string::npos) << c.classes_note;
}

TEST_F(PlyClasses, RealAhn3PlyKeepsExactlyItsClass2Points) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string path = test::dataFile("ahn3_delft_merged.ply");
  TORRT_REQUIRE_DATA_FILE("ahn3_delft_merged.ply");
  // The test's own reading of the file: the header's vertex properties, then each record's
  // x, y, z and classification.
  std::ifstream in(path, std::ios::binary);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t end = data.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  std::istringstream h(data.substr(0, end));
  std::size_t count = 0, row = 0, off_x = 0, off_c = std::string::npos;
  for (std::string line; std::getline(h, line);) {
    std::istringstream w(line);
    std::string k, type, name;
    w >> k;
    if (k == "element") w >> name >> count;
    if (k != "property") continue;
    w >> type >> name;
    if (name == "x") off_x = row;
    if (name == "classification") off_c = row;
    ASSERT_TRUE(type == "float" || type == "uchar" || type == "ushort") << line;
    row += type == "float" ? 4 : type == "ushort" ? 2 : 1;
  }
  ASSERT_NE(off_c, std::string::npos) << "no classification property";
  const std::size_t body = end + 11;
  ASSERT_EQ(data.size() - body, count * row);
  std::vector<Vec3> class2;
  std::size_t noise = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const char* rec = data.data() + body + i * row;
    const auto c = static_cast<unsigned char>(rec[off_c]);
    if (c == 7 || c == 18) ++noise;
    if (c != 2) continue;
    float v[3];
    std::memcpy(v, rec + off_x, 12);
    class2.emplace_back(v[0], v[1], v[2]);
  }
  ASSERT_GT(class2.size(), 0u);
  ASSERT_LT(class2.size(), count);
  const RawCloud two = readPointCloudFile(path, keepOnly({2}));
  EXPECT_EQ(two.points.size(), class2.size());
  EXPECT_EQ(two.class_dropped, count - class2.size());
  EXPECT_EQ(two.points, class2);
  const RawCloud def = readPointCloudFile(path);
  EXPECT_EQ(def.points.size(), count - noise);
  EXPECT_NE(def.classes_note.find("2: " + std::to_string(class2.size())), std::string::npos) << def.classes_note;
}

TEST_F(PlyClasses, ALargeBinaryPlyDecodedOnTwoThreadsDropsAndCountsTheSameClasses) {
  // Above decodeRecords' 2^21 records the body is split over two threads: the classes of both
  // halves must be filtered and counted, and the kept points stay in file order.
  constexpr std::size_t kPoints = 2'200'000;
  std::string s = header("binary_little_endian", kPoints, "property uchar classification");
  s.reserve(s.size() + kPoints * 16);
  std::vector<Vec3f> want;
  std::size_t noise = 0, ground = 0;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const float v[3] = {static_cast<float>(i % 1500) * 0.5f, static_cast<float>(i / 1500) * 0.5f,
                        static_cast<float>(i % 7)};
    const unsigned char c = i % 23 == 0 ? 7 : i % 31 == 0 ? 18 : i % 2 == 0 ? 2 : 1;
    s.append(reinterpret_cast<const char*>(v), 12);
    s.append(2, '\0');  // intensity
    s.push_back(static_cast<char>(c));
    s.push_back('\0');  // red
    if (c == 7 || c == 18) {
      ++noise;
      continue;
    }
    if (c == 2) ++ground;
    want.emplace_back(v[0], v[1], v[2]);
  }
  const std::string path = write("large.ply", s);
  std::string().swap(s);
  RawCloud info;
  CleaningOptions keep_all;
  keep_all.drop_duplicates = false;
  keep_all.remove_outliers = false;
  const MapPtr m = loadMap({path}, keep_all, MapReadOptions{}, &info);
  EXPECT_EQ(info.class_dropped, noise);
  EXPECT_NE(info.classes_note.find("kept classes {1: " + std::to_string(want.size() - ground) +
                                   ", 2: " + std::to_string(ground) + "}"),
            std::string::npos)
      << info.classes_note;
  ASSERT_EQ(m->size(), want.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < want.size(); ++i)
    if ((m->toFile(m->points()[i].cast<double>()) - want[i].cast<double>()).cwiseAbs().maxCoeff() > 1e-3 && ++wrong < 5)
      ADD_FAILURE() << "point " << i << " is " << m->toFile(m->points()[i].cast<double>()).transpose()
                    << ", the file has " << want[i].transpose();
  EXPECT_EQ(wrong, 0u);
}
