// The CRS: GeoKeys (EPSG code, linear units in metres, feet and US survey feet), the WKT record
// (WKT1, compound, WKT2), which of the two wins, and malformed records.
#include "io/las_detail.hpp"
#include "las_writer.hpp"
#include "support/data.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/las.hpp"

#include <gtest/gtest.h>

namespace torrt {
namespace {

constexpr double kUsFoot = 1200.0 / 3937.0;

LasCrs crsOf(const std::vector<test::LasTestRecord>& vlrs, int minor = 2, std::uint16_t global_encoding = 0) {
  test::LasTestFile f;
  f.minor = minor;
  f.global_encoding = global_encoding;
  f.points = test::lasTestPoints(3, 31, 6);
  f.vlrs = vlrs;
  return readLasInfo(test::writeBytes(test::tempDir("las_crs"), "crs.las", test::lasBytes(f))).crs;
}

test::LasTestRecord keys(const std::vector<std::array<std::uint16_t, 4>>& k) {
  return {"LASF_Projection", 34735, test::geoKeyDirectory(k)};
}
test::LasTestRecord wkt(const std::string& text) { return {"LASF_Projection", 2112, text + std::string(1, '\0')}; }

TEST(LasCrs, NoCrsRecordsMeanMetresNotStated) {
  const LasCrs c = crsOf({});
  EXPECT_EQ(c.epsg, 0);
  EXPECT_EQ(c.horizontal_unit_to_m, 1.0);
  EXPECT_EQ(c.vertical_unit_to_m, 1.0);
  EXPECT_FALSE(c.horizontal_unit_stated);
  EXPECT_FALSE(c.vertical_unit_stated);
}

TEST(LasCrs, ProjectedKeysInFeetWithoutAVerticalUnit) {
  const LasCrs c = crsOf({keys({{1024, 0, 1, 1}, {3072, 0, 1, 2994}, {3076, 0, 1, 9002}})});
  EXPECT_EQ(c.epsg, 2994);
  EXPECT_FALSE(c.geographic);
  EXPECT_EQ(c.horizontal_unit_to_m, 0.3048);
  EXPECT_TRUE(c.horizontal_unit_stated);
  EXPECT_EQ(c.vertical_unit_to_m, 0.3048);  // not stated: the horizontal unit
  EXPECT_FALSE(c.vertical_unit_stated);
  EXPECT_NE(c.units_note.find("ProjLinearUnitsGeoKey 9002"), std::string::npos) << c.units_note;
}

TEST(LasCrs, UsSurveyFeetHorizontalAndMetresVertical) {
  const LasCrs c = crsOf({keys({{3072, 0, 1, 2286}, {3076, 0, 1, 9003}, {4099, 0, 1, 9001}})});
  EXPECT_EQ(c.epsg, 2286);
  EXPECT_EQ(c.horizontal_unit_to_m, kUsFoot);
  EXPECT_EQ(c.vertical_unit_to_m, 1.0);
  EXPECT_TRUE(c.vertical_unit_stated);
}

TEST(LasCrs, GeographicKeys) {
  const LasCrs c = crsOf({keys({{1024, 0, 1, 2}, {2048, 0, 1, 4326}, {4099, 0, 1, 9003}})});
  EXPECT_EQ(c.epsg, 4326);
  EXPECT_TRUE(c.geographic);
  EXPECT_FALSE(c.horizontal_unit_stated);
  EXPECT_NE(c.units_note.find("geographic"), std::string::npos) << c.units_note;
  EXPECT_EQ(c.vertical_unit_to_m, kUsFoot);
}

TEST(LasCrs, UserDefinedUnitSizeFromTheDoubleParams) {
  const LasCrs c = crsOf({keys({{3072, 0, 1, 32767}, {3076, 0, 1, 32767}, {3077, 34736, 1, 1}}),
                          {"LASF_Projection", 34736, test::geoDoubles({7.0, 0.5})}});
  EXPECT_EQ(c.epsg, 0);  // user-defined: no EPSG code
  EXPECT_EQ(c.horizontal_unit_to_m, 0.5);
}

TEST(LasCrs, BadKeysAreRejected) {
  EXPECT_THROW(crsOf({keys({{3076, 0, 1, 9999}})}), IoError);                        // unknown unit
  EXPECT_THROW(crsOf({keys({{3076, 34736, 1, 0}})}), IoError);                       // unit not a SHORT
  EXPECT_THROW(crsOf({keys({{3076, 0, 1, 32767}, {3077, 34736, 1, 4}})}), IoError);  // index past the doubles
  std::string short_dir = test::geoKeyDirectory({{3076, 0, 1, 9002}});
  short_dir.resize(12);  // claims 1 key, holds half of it
  try {
    crsOf({{"LASF_Projection", 34735, short_dir}});
    ADD_FAILURE() << "accepted a truncated key directory";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("1 keys need 16 bytes"), std::string::npos) << e.what();
  }
}

TEST(LasCrs, WktProjectedInUsFeet) {
  const std::string w =
      "PROJCS[\"NAD83 / Oregon GIC Lambert (ft)\",GEOGCS[\"NAD83\",DATUM[\"North_American_Datum_1983\","
      "SPHEROID[\"GRS 1980\",6378137,298.257222101]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],"
      "PROJECTION[\"Lambert_Conformal_Conic_2SP\"],UNIT[\"US survey "
      "foot\",0.3048006096012192,AUTHORITY[\"EPSG\",\"9003\"]],"
      "AXIS[\"X\",EAST],AXIS[\"Y\",NORTH],AUTHORITY[\"EPSG\",\"2992\"]]";
  const LasCrs c = crsOf({wkt(w)});
  EXPECT_EQ(c.wkt, w);
  EXPECT_EQ(c.epsg, 2992);
  EXPECT_DOUBLE_EQ(c.horizontal_unit_to_m, 0.3048006096012192);
  EXPECT_DOUBLE_EQ(c.vertical_unit_to_m, 0.3048006096012192);
  EXPECT_TRUE(c.horizontal_unit_stated);
}

TEST(LasCrs, WktCompoundWkt2AndGeographic) {
  struct Case {
    const char* what;
    std::string wkt;
    las_detail::WktUnits want;
  };
  const Case cases[] = {
      {"compound with a vertical CRS in US feet",
       "COMPD_CS[\"x + y\",PROJCS[\"p\",GEOGCS[\"g\",UNIT[\"degree\",0.0174532925199433]],UNIT[\"metre\",1],"
       "AUTHORITY[\"EPSG\",\"32610\"]],VERT_CS[\"NAVD88 height (ftUS)\",VERT_DATUM[\"d\",2005],"
       "UNIT[\"US survey foot\",0.304800609601219],AXIS[\"Up\",UP]]]",
       {32610, false, 1.0, 0.304800609601219}},
      {"WKT2 with the unit on the axes",
       "PROJCRS[\"p\",BASEGEOGCRS[\"g\",DATUM[\"d\",ELLIPSOID[\"e\",6378137,298.257222101,LENGTHUNIT[\"metre\",1]]],"
       "ANGLEUNIT[\"degree\",0.0174532925199433]],CONVERSION[\"c\",METHOD[\"m\"],PARAMETER[\"k\",1,"
       "SCALEUNIT[\"unity\",1]]],CS[Cartesian,2],AXIS[\"easting (X)\",east,ORDER[1],LENGTHUNIT[\"foot\",0.3048]],"
       "AXIS[\"northing (Y)\",north,ORDER[2],LENGTHUNIT[\"foot\",0.3048]],ID[\"EPSG\",2994]]",
       {2994, false, 0.3048, 0.0}},
      {"geographic",
       "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
       "UNIT[\"degree\",0.0174532925199433],AUTHORITY[\"EPSG\",\"4326\"]]",
       {4326, true, 0.0, 0.0}},
  };
  for (const Case& c : cases) {
    const auto u = las_detail::parseWktUnits("w", c.wkt);
    EXPECT_EQ(u.epsg, c.want.epsg) << c.what;
    EXPECT_EQ(u.geographic, c.want.geographic) << c.what;
    EXPECT_EQ(u.horizontal_unit_to_m, c.want.horizontal_unit_to_m) << c.what;
    EXPECT_EQ(u.vertical_unit_to_m, c.want.vertical_unit_to_m) << c.what;
  }
}

TEST(LasCrs, MalformedWktIsRejectedWithItsPosition) {
  for (const char* bad : {"PROJCS[\"x\",UNIT[\"foot\",0.3048]", "PROJCS[\"x\",UNIT[\"foot\",abc]]", "PROJCS[\"x]",
                          "PROJCS[\"x\"] trailing", "[", "PROJCS[\"x\",UNIT[\"foot\",-1]]"}) {
    try {
      las_detail::parseWktUnits("f.las", bad);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("f.las: WKT record: ", 0), 0u) << e.what();
    }
  }
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "A[";
  EXPECT_THROW(las_detail::parseWktUnits("f.las", deep), IoError);
}

TEST(LasCrs, KeysWinUnlessTheWktBitIsSet) {
  const auto both =
      std::vector<test::LasTestRecord>{keys({{3072, 0, 1, 2994}, {3076, 0, 1, 9002}}),
                                       wkt("PROJCS[\"m\",UNIT[\"metre\",1],AUTHORITY[\"EPSG\",\"32610\"]]")};
  const LasCrs by_keys = crsOf(both, 4, 0);
  EXPECT_EQ(by_keys.epsg, 2994);
  EXPECT_EQ(by_keys.horizontal_unit_to_m, 0.3048);
  const LasCrs by_wkt = crsOf(both, 4, 1u << 4);
  EXPECT_EQ(by_wkt.epsg, 32610);
  EXPECT_EQ(by_wkt.horizontal_unit_to_m, 1.0);
  EXPECT_TRUE(by_wkt.horizontal_unit_stated);
}

TEST(LasCrs, WktUnitWhereTheKeysStateNone) {
  const LasCrs c = crsOf({keys({{3072, 0, 1, 2994}}), wkt("PROJCS[\"f\",UNIT[\"foot\",0.3048]]")});
  EXPECT_EQ(c.epsg, 2994);
  EXPECT_EQ(c.horizontal_unit_to_m, 0.3048);
  EXPECT_NE(c.units_note.find("WKT"), std::string::npos) << c.units_note;
}

TEST(LasCrs, LinearUnitCodes) {
  EXPECT_EQ(epsgLinearUnitToM(9001), 1.0);
  EXPECT_EQ(epsgLinearUnitToM(9002), 0.3048);
  EXPECT_EQ(epsgLinearUnitToM(9003), kUsFoot);
  EXPECT_EQ(epsgLinearUnitToM(9102), 0.0);  // degree: not linear
}

}  // namespace
}  // namespace torrt
