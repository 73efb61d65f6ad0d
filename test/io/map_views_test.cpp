// The map context of the flight plots: the height raster and the profile along the track, each
// against a brute-force count over every point, and the SVG they end up in.
#include "torrt/core/error.hpp"
#include "torrt/io/flight_log.hpp"
#include "torrt/io/svg.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using namespace torrt;

namespace {

std::size_t countOf(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

/// A 40 m x 30 m ground at z = 2 (1 m grid) with a 6 m x 6 m tower of height 20 at (20, 15),
/// shifted by `shift` (a UTM-sized shift gives the map a non-zero offset).
MapPtr towerMap(const Vec3& shift) {
  std::vector<Vec3> pts;
  for (int x = 0; x <= 40; ++x)
    for (int y = 0; y <= 30; ++y) {
      const bool tower = std::abs(x - 20) <= 3 && std::abs(y - 15) <= 3;
      pts.push_back(shift + Vec3(x, y, tower ? 20.0 : 2.0 + 0.01 * ((x * 7 + y) % 5)));
    }
  return PointCloudMap::fromPoints(pts, CleaningOptions{}, "tower");
}

TEST(MapViews, HeightRasterIsTheHighestPointPerCell) {
  for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(630000.0, 4834000.0, 50.0)}) {
    const MapPtr map = towerMap(shift);
    const SvgRaster r = mapHeightRaster(*map, 20);
    ASSERT_EQ(r.nx, 20);
    EXPECT_EQ(r.ny, 15);
    EXPECT_DOUBLE_EQ(r.cell_x, 2.0);
    EXPECT_NEAR(r.x0, shift.x(), 1e-6);
    EXPECT_NEAR(r.y0, shift.y(), 1e-6);
    // Brute force: every point's cell, in the file frame.
    std::vector<double> want(r.values.size(), -std::numeric_limits<double>::infinity());
    for (const Vec3f& p : map->points()) {
      const Vec3 q = map->toFile(p.cast<double>());
      const int ix = std::min(static_cast<int>(std::floor((q.x() - r.x0) / r.cell_x)), r.nx - 1);
      const int iy = std::min(static_cast<int>(std::floor((q.y() - r.y0) / r.cell_y)), r.ny - 1);
      double& w = want[static_cast<std::size_t>(iy * r.nx + ix)];
      w = std::max(w, q.z());
    }
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(r.values[i], want[i], 1e-4) << i;
    EXPECT_NEAR(r.values[static_cast<std::size_t>(7 * r.nx + 10)], shift.z() + 20.0, 1e-4);  // the tower's cell
  }
  EXPECT_THROW(mapHeightRaster(*towerMap(Vec3::Zero()), 0), InvalidArgument);
}

TEST(MapViews, ProfileIsTheHighestPointWithinTheRadius) {
  const Vec3 shift(630000.0, 4834000.0, 0.0);
  const MapPtr map = towerMap(shift);
  std::vector<Vec3> stations;
  for (int i = 0; i <= 100; ++i) stations.push_back(shift + Vec3(-5.0 + 0.5 * i, 15.3 + 0.07 * i, 30.0));
  stations.push_back(shift + Vec3(500.0, 500.0, 0.0));  // far off the map
  for (const double radius : {0.7, 2.5, 6.0}) {
    const std::vector<double> got = mapProfile(*map, stations, radius);
    ASSERT_EQ(got.size(), stations.size());
    for (std::size_t i = 0; i < stations.size(); ++i) {
      double best = -std::numeric_limits<double>::infinity();
      for (const Vec3f& p : map->points()) {
        const Vec3 q = map->toFile(p.cast<double>());
        if ((q - stations[i]).head<2>().norm() <= radius) best = std::max(best, q.z());
      }
      if (std::isfinite(best))
        EXPECT_NEAR(got[i], best, 1e-4) << "station " << i << " radius " << radius;
      else
        EXPECT_TRUE(std::isnan(got[i])) << "station " << i << " radius " << radius;
    }
    EXPECT_TRUE(std::isnan(got.back()));
  }
  EXPECT_THROW(mapProfile(*map, stations, 0.0), InvalidArgument);
}

TEST(MapViews, RasterPlotHasTheColourBarAndIsDeterministic) {
  SvgPlotOptions o;
  o.title = "t";
  o.equal_aspect = true;
  o.raster = mapHeightRaster(*towerMap(Vec3::Zero()), 20);
  SvgSeries s{"path", {0, 40}, {0, 30}, "#d62728", 1.5, false, "", 1.0};
  const std::string a = svgLinePlot({s}, o);
  EXPECT_EQ(a, svgLinePlot({s}, o));
  EXPECT_NE(a.find(">map height [m]</text>"), std::string::npos);
  // Runs of one level merge: far fewer rectangles than the 300 cells (+ 32 colour-bar levels).
  const std::size_t rects = countOf(a, "<rect ");
  EXPECT_GT(rects, 32u + 15u);
  EXPECT_LT(rects, 32u + 150u);
  // A flat raster (one value, here a UTM-sized height) still gets a colour bar with ticks.
  SvgPlotOptions flat = o;
  std::fill(flat.raster->values.begin(), flat.raster->values.end(), 5403123.25);
  const std::string f = svgLinePlot({s}, flat);
  EXPECT_NE(f.find(">5403123.0</text>"), std::string::npos);
  o.raster->values.pop_back();
  EXPECT_THROW(svgLinePlot({s}, o), InvalidArgument);
}

TEST(MapViews, FlightPlotsDrawTheMapWhenGiven) {
  const MapPtr map = towerMap(Vec3::Zero());
  SimResult res;
  for (int i = 0; i <= 200; ++i) {
    FlightSample f;
    f.t_s = 0.1 * i;
    f.desired.p_w_m = Vec3(0.2 * i, 15.0, 25.0);
    f.state.p_w_m = f.desired.p_w_m + Vec3(0.0, 0.1, -0.05);
    res.log.push_back(f);
  }
  const auto plain = flightPlots(res);
  const auto with_map = flightPlots(res, map.get(), 3.0);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(with_map.size(), 3u);
  EXPECT_EQ(plain[0].second.find("map height"), std::string::npos);
  EXPECT_NE(with_map[0].second.find("map height [m]"), std::string::npos);
  EXPECT_NE(with_map[1].second.find("highest point within S"), std::string::npos);
  EXPECT_NE(with_map[1].second.find("planned z \u00b1 S"), std::string::npos);
  EXPECT_EQ(countOf(with_map[1].second, "<polygon "), 3u);  // two profiles and the S band
  EXPECT_EQ(with_map[2].second, plain[2].second);           // the error plot has no map
  EXPECT_EQ(with_map, flightPlots(res, map.get(), 3.0));
}

}  // namespace
