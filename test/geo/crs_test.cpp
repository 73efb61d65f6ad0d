// GeoTransform against an independent transform: PROJ's own cs2cs command line (proj-bin), which
// chooses its operation per point, takes coordinates in the CRS's native units and prints
// latitude first. Distances are compared on the ground (1 cm) rather than in degrees.
#include "torrt/core/error.hpp"
#include "torrt/geo/crs.hpp"

#include "support/process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

using torrt::GeoTransform;
using torrt::LonLat;
using torrt::Vec3;

namespace {

constexpr double kMetresPerDegree = 111320.0;  // along a meridian, good to 1 % for the 1 cm check

bool haveCs2cs() { return torrt::test::runCommand("command -v cs2cs").code == 0; }

#define REQUIRE_CS2CS()                                                            \
  do {                                                                             \
    if (!haveCs2cs()) GTEST_SKIP() << "cs2cs not found: apt-get install proj-bin"; \
  } while (0)

// cs2cs from `crs` to `target` of points in the CRS's native units; returns rows of 3 numbers
// (for a geographic target: lat, lon, h).
std::vector<Vec3> cs2cs(const std::string& crs, const std::string& target, const std::vector<Vec3>& native) {
  std::ostringstream in;
  in.precision(17);
  for (const Vec3& p : native) {
    in << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  const torrt::test::CommandResult r =
      torrt::test::runCommand("printf '" + in.str() + "' | cs2cs -d 12 " + crs + " " + target);
  EXPECT_EQ(r.code, 0) << r.err;
  std::istringstream out(r.out);
  std::vector<Vec3> rows;
  double a = 0, b = 0, c = 0;
  while (out >> a >> b >> c) {
    rows.emplace_back(a, b, c);
  }
  EXPECT_EQ(rows.size(), native.size()) << r.out << r.err;
  return rows;
}

double groundDistanceM(const LonLat& a, double lat_deg, double lon_deg) {
  const double dn = (a.lat_deg - lat_deg) * kMetresPerDegree;
  const double de = (a.lon_deg - lon_deg) * kMetresPerDegree * std::cos(lat_deg * M_PI / 180.0);
  return std::hypot(dn, de);
}

// AHN3-like points around Delft in RD New (EPSG:28992), metres.
const std::vector<Vec3> kDelft = {
    {85000.0, 446000.0, 0.0}, {85123.456, 446789.012, 12.5}, {84000.0, 447500.0, -3.0}, {86250.75, 445010.25, 60.0}};

}  // namespace

TEST(GeoTransform, RdNewAgreesWithCs2csWithinOneCentimetre) {
  REQUIRE_CS2CS();
  const GeoTransform t("EPSG:28992", kDelft.front());
  const std::vector<Vec3> ref = cs2cs("EPSG:28992", "EPSG:4326", kDelft);
  ASSERT_EQ(ref.size(), kDelft.size());
  for (std::size_t i = 0; i < kDelft.size(); ++i) {
    const LonLat ll = t.toLonLat(kDelft[i]);
    EXPECT_NEAR(ll.lon_deg, 4.37, 0.05);  // lon/lat order, not lat/lon
    EXPECT_NEAR(ll.lat_deg, 52.0, 0.05);
    EXPECT_LT(groundDistanceM(ll, ref[i].x(), ref[i].y()), 0.01) << i;
  }
}

TEST(GeoTransform, RdNewReportsTheOperationAndItsAccuracy) {
  const GeoTransform t("EPSG:28992", kDelft.front());
  const torrt::GeoTransformReport& r = t.report();
  EXPECT_EQ(r.source_crs, "EPSG:28992");
  EXPECT_EQ(r.source_crs_name, "Amersfoort / RD New");
  EXPECT_NE(r.horizontal_operation.find("Amersfoort to WGS 84"), std::string::npos) << r.horizontal_operation;
  EXPECT_NE(r.horizontal_definition.find("+proj=sterea"), std::string::npos) << r.horizontal_definition;
  EXPECT_GT(r.horizontal_accuracy_m, 0.0);
  EXPECT_LE(r.horizontal_accuracy_m, 1.0);
  EXPECT_FALSE(r.horizontal_ballpark);
  EXPECT_DOUBLE_EQ(r.crs_unit_m, 1.0);
  // A 2D CRS says nothing about its heights: no absolute altitude, and the queries refuse.
  EXPECT_FALSE(t.hasAbsoluteAltitude());
  EXPECT_NE(r.vertical_note.find("relative to home"), std::string::npos) << r.vertical_note;
  EXPECT_THROW(t.mslHeight(kDelft.front()), torrt::InvalidArgument);
  EXPECT_THROW(t.ellipsoidHeight(kDelft.front()), torrt::InvalidArgument);
  EXPECT_THROW(t.fromLonLatMsl(LonLat{4.37, 52.0}, 10.0), torrt::InvalidArgument);
}

TEST(GeoTransform, InverseRoundTripsToAMillimetre) {
  const GeoTransform t("EPSG:28992", kDelft.front());
  for (const Vec3& p : kDelft) {
    const Vec3 back = t.fromLonLat(t.toLonLat(p), p.z());
    EXPECT_LT((back - p).norm(), 1e-3) << torrt::formatVec(p) << " -> " << torrt::formatVec(back);
  }
}

TEST(GeoTransform, NapHeightsWithoutTheirGridAreNotMadeAbsolute) {
  // proj-data has no NAP geoid grid: PROJ's only offline answer is a ballpark (ellipsoid height =
  // NAP height, ~43 m off at Delft, with a horizontal ballpark ~100 m off). Neither may be used:
  // the horizontal part must equal the 2D CRS's, and heights must stay relative.
  const GeoTransform compound("EPSG:28992+5709", kDelft.front());
  const GeoTransform plain("EPSG:28992", kDelft.front());
  EXPECT_FALSE(compound.hasAbsoluteAltitude());
  EXPECT_NE(compound.report().vertical_note.find("NAP"), std::string::npos) << compound.report().vertical_note;
  for (const Vec3& p : kDelft) {
    const LonLat a = compound.toLonLat(p);
    const LonLat b = plain.toLonLat(p);
    EXPECT_LT(groundDistanceM(a, b.lat_deg, b.lon_deg), 1e-6);
  }
}

TEST(GeoTransform, Egm96HeightsConvertOffline) {
  // UTM 31N + EGM96 height: the EGM96 grid ships with proj-data, so heights are absolute.
  REQUIRE_CS2CS();
  const std::vector<Vec3> pts = {{500000.0, 5760000.0, 20.0}, {501234.5, 5761234.5, 120.0}};
  const GeoTransform t("EPSG:32631+5773", pts.front());
  ASSERT_TRUE(t.hasAbsoluteAltitude()) << t.report().vertical_note;
  const std::vector<Vec3> ref = cs2cs("EPSG:32631+5773", "EPSG:4979", pts);
  ASSERT_EQ(ref.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(t.mslHeight(pts[i]), pts[i].z(), 1e-6);  // already EGM96 heights
    EXPECT_NEAR(t.ellipsoidHeight(pts[i]), ref[i].z(), 0.01);
    EXPECT_GT(std::fabs(t.ellipsoidHeight(pts[i]) - pts[i].z()), 10.0);  // the geoid is ~45 m up
    const Vec3 back = t.fromLonLatMsl(t.toLonLat(pts[i]), t.mslHeight(pts[i]));
    EXPECT_LT((back - pts[i]).norm(), 1e-3);
  }
}

TEST(GeoTransform, FeetCrsTakesMapMetres) {
  // NAD83 / California zone 5 (ftUS): map coordinates arrive in metres, PROJ wants US feet.
  REQUIRE_CS2CS();
  const double us_foot_m = 1200.0 / 3937.0;
  const Vec3 native(6500000.0, 1850000.0, 0.0);  // US feet, near Los Angeles
  const Vec3 p_m = native * us_foot_m;
  const GeoTransform t("EPSG:2229", p_m);
  EXPECT_NEAR(t.report().crs_unit_m, us_foot_m, 1e-12);
  const std::vector<Vec3> ref = cs2cs("EPSG:2229", "EPSG:4326", {native});
  ASSERT_EQ(ref.size(), 1u);
  EXPECT_LT(groundDistanceM(t.toLonLat(p_m), ref[0].x(), ref[0].y()), 0.01);
  EXPECT_LT((t.fromLonLat(t.toLonLat(p_m), 0.0) - p_m).norm(), 1e-3);
}

TEST(GeoTransform, RejectsUnknownAndGeographicCrs) {
  EXPECT_THROW(GeoTransform("EPSG:999999", Vec3::Zero()), torrt::InvalidArgument);
  EXPECT_THROW(GeoTransform("not a crs", Vec3::Zero()), torrt::InvalidArgument);
  try {
    GeoTransform("EPSG:4326", Vec3::Zero());
    FAIL() << "a geographic CRS was accepted";
  } catch (const torrt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("not projected"), std::string::npos) << e.what();
  }
}

TEST(GeoTransform, AcceptsWkt) {
  const std::string wkt = torrt::test::runCommand("projinfo EPSG:28992 -o WKT2_2019 -q").out;
  if (wkt.empty()) {
    GTEST_SKIP() << "projinfo not found: apt-get install proj-bin";
  }
  const GeoTransform a(wkt, kDelft.front());
  const GeoTransform b("EPSG:28992", kDelft.front());
  const LonLat la = a.toLonLat(kDelft[1]);
  const LonLat lb = b.toLonLat(kDelft[1]);
  EXPECT_LT(groundDistanceM(la, lb.lat_deg, lb.lon_deg), 1e-6);
}

TEST(GeoTransform, MovesAndStaysUsable) {
  GeoTransform a("EPSG:28992", kDelft.front());
  const LonLat before = a.toLonLat(kDelft[1]);
  GeoTransform b(std::move(a));
  const LonLat after = b.toLonLat(kDelft[1]);
  EXPECT_EQ(before.lon_deg, after.lon_deg);
  EXPECT_EQ(before.lat_deg, after.lat_deg);
}
