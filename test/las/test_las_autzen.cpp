// The real autzen_trim.las (PDAL's test data) against autzen_trim.ply, the same points converted
// to metres (x 0.3048) with a local x/y offset subtracted and stored as float32.
#include "support/data.hpp"
#include "torrt/io/las.hpp"
#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace torrt {
namespace {

TEST(LasAutzen, HeaderAndCrsAreWhatTheFileSays) {
  TORRT_REQUIRE_REAL_MAPS();
  const LasInfo info = readLasInfo(test::dataFile("autzen_trim.las"));
  EXPECT_EQ(info.format, "las-1.2-pdrf3");
  EXPECT_EQ(info.header.point_count, 110000u);
  EXPECT_EQ(info.header.record_length, 34);
  EXPECT_EQ(info.header.scale, Vec3::Constant(0.01));
  // GeoKeys: user-defined (32767) projected and geographic CS, datum 6152 (NAD83 HARN), Lambert
  // conformal conic, ProjLinearUnitsGeoKey 9002 (international foot), no VerticalUnitsGeoKey; the
  // WKT names no EPSG code either. So: no EPSG code, feet in all three axes.
  EXPECT_EQ(info.crs.epsg, 0);
  EXPECT_FALSE(info.crs.geographic);
  EXPECT_EQ(info.crs.horizontal_unit_to_m, 0.3048);
  EXPECT_TRUE(info.crs.horizontal_unit_stated);
  EXPECT_EQ(info.crs.vertical_unit_to_m, 0.3048);
  EXPECT_FALSE(info.crs.vertical_unit_stated);
  EXPECT_NE(info.crs.wkt.find("NAD_1983_HARN_Lambert_Conformal_Conic"), std::string::npos);
  std::cout << "autzen_trim.las: " << info.format << ", " << info.header.point_count << " points, "
            << info.header.generating_software << "; " << info.crs.units_note << "\n";
}

TEST(LasAutzen, PointsMatchThePlyInMetres) {
  TORRT_REQUIRE_REAL_MAPS();
  LasReadOptions all;
  all.drop_classes.clear();
  const auto t0 = std::chrono::steady_clock::now();
  const LasCloud las = readLas(test::dataFile("autzen_trim.las"), all);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RawCloud ply = readPointCloudFile(test::dataFile("autzen_trim.ply"));
  ASSERT_EQ(las.points.size(), 110000u);
  ASSERT_EQ(ply.points.size(), las.points.size());
  EXPECT_EQ(las.kept_by_class[1] + las.kept_by_class[2], 110000u);  // unclassified and ground only

  // The PLY's header: "offset_xyz 193853.000 258755.000 0.000 (add to x,y,z to get original coordinates)".
  const Vec3 ply_offset(193853.0, 258755.0, 0.0);
  const double to_m = las.info.crs.horizontal_unit_to_m;
  double worst = 0;
  for (std::size_t i = 0; i < las.points.size(); ++i) {
    const Vec3 las_m = las.points[i] * to_m - ply_offset;
    worst = std::max(worst, (las_m - ply.points[i]).cwiseAbs().maxCoeff());
  }
  // float32 of values below 512 m is exact to 2^-15 m (3e-5 m); 0.01 ft is 3 mm.
  EXPECT_LT(worst, 1e-4);
  std::cout << "autzen: worst |LAS x 0.3048 - offset - PLY| = " << worst << " m over " << las.points.size()
            << " points; readLas took " << secs * 1e3 << " ms (" << las.points.size() / secs / 1e6 << " M points/s)\n";
}

}  // namespace
}  // namespace torrt
