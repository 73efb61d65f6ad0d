// LAS through MapReadOptions: the class filter as requested, a file's stated unit against a
// given one, and tiles that disagree on CRS or units.
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

namespace torrt {
namespace {

test::LasTestRecord keys(const std::vector<std::array<std::uint16_t, 4>>& k) {
  return {"LASF_Projection", 34735, test::geoKeyDirectory(k)};
}

/// 21 points a class for classes 0..20, in file units; `vlrs` state the CRS and units.
std::string lasFile(const std::string& name, const std::vector<test::LasTestRecord>& vlrs, std::size_t n = 21 * 4) {
  test::LasTestFile f;
  f.minor = 4;
  f.format = 6;
  f.scale = Vec3(0.01, 0.01, 0.01);
  f.offset = Vec3(0, 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    test::LasTestPoint p;
    p.x = static_cast<std::int32_t>(100 * i);
    p.y = static_cast<std::int32_t>(50 * i);
    p.z = static_cast<std::int32_t>(10 * i);
    p.cls = static_cast<std::uint8_t>(i % 21);
    f.points.push_back(p);
  }
  f.vlrs = vlrs;
  return test::writeBytes(test::tempDir("survey_las"), name, test::lasBytes(f));
}

std::string ioError(const std::vector<std::string>& paths, const MapReadOptions& o) {
  try {
    readPointCloudFiles(paths, o);
  } catch (const IoError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SurveyLas, ClassFilterAsRequestedAndRecorded) {
  const std::string p = lasFile("classes.las", {});
  RawCloud def = readPointCloudFile(p);
  EXPECT_EQ(def.class_dropped, 8u);  // 4 points each of classes 7 and 18
  EXPECT_FALSE(def.classes_requested);
  EXPECT_NE(def.classes_note.find("dropped {7: 4, 18: 4}"), std::string::npos) << def.classes_note;
  EXPECT_NE(def.classes_note.find("dropped by default"), std::string::npos) << def.classes_note;
  EXPECT_NE(def.classes_note.find("against the kept classes"), std::string::npos) << def.classes_note;

  MapReadOptions o;
  o.keep_classes = {2, 6};
  o.classes_requested = true;
  const RawCloud kept = readPointCloudFile(p, o);
  EXPECT_EQ(kept.points.size(), 8u);
  EXPECT_TRUE(kept.classes_requested);
  EXPECT_NE(kept.classes_note.find("kept classes {2: 4, 6: 4}"), std::string::npos) << kept.classes_note;
  EXPECT_NE(kept.classes_note.find("as requested"), std::string::npos) << kept.classes_note;
  // Every point kept carries class 2 or 6: points i with i % 21 in {2, 6}, at x = i metres.
  for (const Vec3& q : kept.points) {
    const auto i = static_cast<int>(std::lround(q.x()));
    EXPECT_TRUE(i % 21 == 2 || i % 21 == 6) << q.transpose();
  }
  MapReadOptions none;
  none.drop_classes = {};
  none.classes_requested = true;
  EXPECT_EQ(readPointCloudFile(p, none).points.size(), 84u);
}

TEST(SurveyLas, AStatedUnitWinsAndADisagreeingOneIsAnError) {
  const std::string feet = lasFile("feet.las", {keys({{1024, 0, 1, 1}, {3072, 0, 1, 2994}, {3076, 0, 1, 9002}})});
  const std::string bare = lasFile("bare.las", {});
  MapReadOptions ft;
  ft.unit_to_m = 0.3048;
  RawCloud c = readPointCloudFile(feet, ft);  // agrees with the file: fine
  EXPECT_EQ(c.unit_to_m, 0.3048);
  EXPECT_EQ(c.vertical_unit_to_m, 0.3048);
  EXPECT_EQ(c.crs, "EPSG:2994");
  EXPECT_DOUBLE_EQ(c.points.at(1).x(), 0.3048);
  MapReadOptions us;
  us.unit_to_m = 1200.0 / 3937.0;
  const std::string e = ioError({feet}, us);
  EXPECT_NE(e.find("feet.las"), std::string::npos) << e;
  EXPECT_NE(e.find("the file states 0.3048 m per horizontal unit"), std::string::npos) << e;
  // A file that states no unit takes the given one, vertical included unless given apart.
  us.vertical_unit_to_m = 1.0;
  c = readPointCloudFile(bare, us);
  EXPECT_EQ(c.unit_to_m, 1200.0 / 3937.0);
  EXPECT_EQ(c.vertical_unit_to_m, 1.0);
  EXPECT_DOUBLE_EQ(c.points.at(1).y(), 0.5 * 1200.0 / 3937.0);
  EXPECT_DOUBLE_EQ(c.points.at(1).z(), 0.1);
  EXPECT_NE(c.units_note.find("horizontal unit given"), std::string::npos) << c.units_note;
}

TEST(SurveyLas, TilesMustShareCrsAndUnits) {
  const std::string a = lasFile("a.las", {keys({{1024, 0, 1, 1}, {3072, 0, 1, 28992}})});
  const std::string b = lasFile("b.las", {keys({{1024, 0, 1, 1}, {3072, 0, 1, 32631}})});
  const std::string f = lasFile("f.las", {keys({{1024, 0, 1, 1}, {3072, 0, 1, 28992}, {3076, 0, 1, 9002}})});
  const std::string bare = lasFile("n.las", {});
  std::string e = ioError({a, b}, {});
  EXPECT_NE(e.find("b.las: CRS EPSG:32631 differs from EPSG:28992 of "), std::string::npos) << e;
  EXPECT_NE(e.find("a.las"), std::string::npos) << e;
  e = ioError({a, f}, {});
  EXPECT_NE(e.find("f.las: units 0.3048 / 0.3048 m"), std::string::npos) << e;
  EXPECT_NE(e.find("a.las (tiles must share their units)"), std::string::npos) << e;
  // A tile that states no CRS agrees with any: merged, the CRS is the one stated.
  const RawCloud m = readPointCloudFiles({bare, a}, {});
  EXPECT_EQ(m.crs, "EPSG:28992");
  EXPECT_EQ(m.points.size(), 2u * 76u);
  EXPECT_EQ(m.class_dropped, 16u);
  EXPECT_NE(m.classes_note.find("dropped {7: 8, 18: 8}"), std::string::npos) << m.classes_note;
}

}  // namespace
}  // namespace torrt
