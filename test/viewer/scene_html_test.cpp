// scene.html without a browser: determinism, the decimation budget, escaping, the embedded data.
#include "torrt/io/scene_html.hpp"

#include "torrt/core/error.hpp"
#include "viewer/viewer_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

namespace torrt {
namespace {

std::size_t countOf(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

std::vector<std::uint8_t> unbase64(const std::string& s) {
  const std::string abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<std::uint32_t>(abc.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>(acc >> bits));
    }
  }
  return out;
}

Vec3 vecField(const std::string& html, const std::string& key) {
  std::smatch m;
  const std::string num = "(-?[0-9.eE+-]+)";
  EXPECT_TRUE(std::regex_search(html, m, std::regex("\"" + key + "\": \\[" + num + ", " + num + ", " + num + "\\]")))
      << key;
  return m.size() == 4 ? Vec3(std::stod(m[1]), std::stod(m[2]), std::stod(m[3])) : Vec3::Zero();
}

TEST(SceneHtml, SameInputGivesTheSameBytes) {
  const std::string a = sceneHtml(test::fullScene()), b = sceneHtml(test::fullScene());
  EXPECT_EQ(a, b);
  SceneHtml other = test::fullScene();
  other.polylines.front().points_m[1].z() += 0.5;
  EXPECT_NE(sceneHtml(other), a);
}

TEST(SceneHtml, PageHasTheViewerAndTheData) {
  const std::string html = sceneHtml(test::fullScene());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<canvas id=\"view\">"), std::string::npos);
  EXPECT_NE(html.find("id=\"scene-data\""), std::string::npos);
  EXPECT_NE(html.find("function drawScene("), std::string::npos);
  EXPECT_NE(html.find("\"name\": \"no-fly\""), std::string::npos);
  EXPECT_NE(html.find("\"value_label\": \"tracking error [m]\""), std::string::npos);
  EXPECT_EQ(html.substr(html.size() - 8), "</html>\n");
}

TEST(SceneHtml, MapPointsRoundTripWithinHalfAQuantisationStep) {
  const SceneHtml s = test::boxScene();
  const std::string html = sceneHtml(s);
  const Vec3 origin = vecField(html, "origin_local"), lo = vecField(html, "lo"), step = vecField(html, "step");
  // The map's "xyz" comes first (std::regex would recurse per character of the long string).
  const std::string key = "\"xyz\": \"";
  const std::size_t b = html.find(key) + key.size();
  ASSERT_GT(b, key.size());
  const std::vector<std::uint8_t> bytes = unbase64(html.substr(b, html.find('"', b) - b));
  ASSERT_EQ(bytes.size(), s.map_points_m.size() * 6);  // under the budget: every point, in order
  double worst = 0.0;
  for (std::size_t i = 0; i < s.map_points_m.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const std::size_t k = 6 * i + 2 * static_cast<std::size_t>(a);
      const auto q = static_cast<std::int16_t>(static_cast<std::uint16_t>(bytes[k] | (bytes[k + 1] << 8)));
      const double p = origin[a] + lo[a] + (q + 32768.0) * step[a];
      worst = std::max(worst, std::abs(p - s.map_points_m[i][a]) / step[a]);
    }
  EXPECT_LE(worst, 0.5 + 1e-3);
}

TEST(SceneHtml, NamesAreEscaped) {
  const std::string evil = "</script><script>alert(\"x\")</script> & <b>bold</b> <!-- \\";
  SceneHtml s = test::fullScene();
  s.title = evil;
  s.polylines.front().name = evil;
  s.stats.push_back({evil, evil});
  s.zones.front().name = evil;
  s.flights.front().name = evil;
  s.flights.front().value_label = evil;
  const std::string html = sceneHtml(s);
  // Only the page's own two script elements open and close.
  EXPECT_EQ(countOf(html, "<script"), 2u);
  EXPECT_EQ(countOf(html, "</script>"), 2u);
  EXPECT_EQ(countOf(html, "<b>"), 0u);
  EXPECT_EQ(countOf(html, "<!--"), 0u);
  EXPECT_NE(html.find("<title>torrt scene</title>"), std::string::npos);  // the script sets the real one
  EXPECT_NE(html.find("\\u003c/script\\u003e\\u003cscript\\u003ealert(\\\"x\\\")"), std::string::npos);
  EXPECT_NE(html.find(" \\u0026 \\u003cb\\u003ebold\\u003c/b\\u003e \\u003c!-- \\\\\""), std::string::npos);
}

TEST(SceneHtml, MalformedInputThrows) {
  SceneHtml s = test::fullScene();
  s.flights.front().value.pop_back();
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
  s = test::fullScene();
  std::swap(s.flights.front().t_s[3], s.flights.front().t_s[4]);
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
  s = test::fullScene();
  s.zones.front().polygon_m.resize(2);
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
  s = test::fullScene();
  s.zones.front().z_max_m = -1.0;
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
  s = test::fullScene();
  s.polylines.front().points_m[0].x() = std::nan("");
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
  s = test::fullScene();
  s.max_map_points = 0;
  EXPECT_THROW(sceneHtml(s), InvalidArgument);
}

TEST(SceneHtml, EmptySceneStillMakesAPage) {
  const std::string html = sceneHtml(SceneHtml{});
  EXPECT_NE(html.find("\"count\": 0"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
}

TEST(DecimateScenePoints, KeepsSmallCloudsWhole) {
  const SceneHtml s = test::boxScene();
  EXPECT_EQ(decimateScenePoints(s.map_points_m, s.map_points_m.size()), s.map_points_m);
  EXPECT_THROW(decimateScenePoints(s.map_points_m, 0), InvalidArgument);
}

TEST(DecimateScenePoints, StaysWithinTheBudgetAndKeepsInputOrder) {
  const SceneHtml s = test::boxScene();
  for (std::size_t budget : {1u, 10u, 1000u, 5000u}) {
    const std::vector<Vec3f> kept = decimateScenePoints(s.map_points_m, budget);
    EXPECT_LE(kept.size(), budget);
    EXPECT_GE(kept.size(), budget / 3) << "over-decimated for budget " << budget;
    // A subsequence of the input.
    std::size_t j = 0;
    for (const Vec3f& p : kept) {
      while (j < s.map_points_m.size() && s.map_points_m[j] != p) ++j;
      ASSERT_LT(j, s.map_points_m.size()) << "point not in input order";
      ++j;
    }
    EXPECT_EQ(decimateScenePoints(s.map_points_m, budget), kept);
  }
}

TEST(DecimateScenePoints, TwoMillionPointPageStaysUnderTwentyMegabytes) {
  // A 600 m x 600 m terrain with walls: 2 M points.
  SceneHtml s = test::boxScene();
  s.map_points_m.clear();
  for (std::uint64_t i = 0; i < 2'000'000; ++i) {
    const double x = 600.0 * test::hashUnit(3 * i), y = 600.0 * test::hashUnit(3 * i + 1);
    const double z = (i % 4 == 0) ? 40.0 * test::hashUnit(3 * i + 2) : 5.0 * std::sin(x / 50.0) * std::cos(y / 70.0);
    s.map_points_m.emplace_back(float(x), float(y), float(z));
  }
  const std::vector<Vec3f> kept = decimateScenePoints(s.map_points_m, kSceneHtmlMaxMapPoints);
  EXPECT_LE(kept.size(), kSceneHtmlMaxMapPoints);
  EXPECT_GE(kept.size(), kSceneHtmlMaxMapPoints / 2);
  const std::string html = sceneHtml(s);
  EXPECT_LE(html.size(), 20u * 1000u * 1000u);
  EXPECT_NE(html.find("\"count\": " + std::to_string(kept.size())), std::string::npos);
  EXPECT_NE(html.find("\"total\": 2000000"), std::string::npos);
  std::printf("2 M points: %zu kept, page %zu bytes\n", kept.size(), html.size());
}

}  // namespace
}  // namespace torrt
