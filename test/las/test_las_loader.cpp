// LAS through the map loader and torrt_plan: autzen_trim.las is the same scan as autzen_trim.ply
// (in metres), so it must analyse the same, and the reports must say what the file said.
#include "support/data.hpp"
#include "support/process.hpp"

#include "torrt/analysis/map_analysis.hpp"
#include "torrt/io/map_io.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

TEST(LasLoader, AutzenAnalysesLikeItsPly) {
  TORRT_REQUIRE_REAL_MAPS();
  RawCloud info;
  const MapPtr las = loadMap(test::dataFile("autzen_trim.las"), CleaningOptions{}, &info);
  const MapPtr ply = loadMap(test::dataFile("autzen_trim.ply"));
  EXPECT_EQ(info.format, "las-1.2-pdrf3");
  EXPECT_EQ(info.unit_to_m, 0.3048);
  EXPECT_EQ(info.vertical_unit_to_m, 0.3048);
  EXPECT_EQ(las->size(), ply->size());
  // The same extent in metres (the PLY had an x/y offset subtracted, which the extent ignores).
  EXPECT_NEAR((las->bounds().size() - ply->bounds().size()).cwiseAbs().maxCoeff(), 0.0, 1e-3);
  const MapAnalysis a = analyzeMap(*las, AnalysisOptions{});
  const MapAnalysis b = analyzeMap(*ply, AnalysisOptions{});
  ASSERT_TRUE(a.ok && b.ok) << a.failure << b.failure;
  EXPECT_NEAR(a.density_ptsm2 / b.density_ptsm2, 1.0, 0.03);
  EXPECT_NEAR(a.step_size_m / b.step_size_m, 1.0, 0.03);
  EXPECT_NEAR(a.spacing.median_m / b.spacing.median_m, 1.0, 0.03);
}

TEST(LasLoader, TorrtPlanRecordsTheCrsAndUnits) {
  TORRT_REQUIRE_REAL_MAPS();
  const std::string dir = test::tempDir("las_cli") + "/an";
  const auto r = test::runCommand("'" TORRT_BINARY_DIR "/apps/torrt_plan' --max-time 600 --map '" +
                                  test::dataFile("autzen_trim.las") + "' --analyze-only --quiet --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = test::slurp(dir + "/analysis.json");
  EXPECT_NE(json.find("\"format\": \"las-1.2-pdrf3\""), std::string::npos) << json.substr(0, 600);
  EXPECT_NE(json.find("\"unit_to_m\": 0.3048"), std::string::npos);
  EXPECT_NE(json.find("\"vertical_unit_to_m\": 0.3048"), std::string::npos);
  EXPECT_NE(json.find("NAD_1983_HARN_Lambert_Conformal_Conic"), std::string::npos);  // the WKT: no EPSG code
  EXPECT_NE(json.find("\"points\": 110000"), std::string::npos);
}

}  // namespace
}  // namespace torrt
