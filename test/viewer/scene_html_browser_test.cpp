// scene.html in a real browser: headless Chromium (software WebGL) opens the page from disk, the
// page draws, reads its own pixels back and reports what it saw in #render-status, which the
// test reads from --dump-dom. A screenshot lands in <build>/test/viewer/ for a person to look at.
#include "torrt/io/scene_html.hpp"

#include "support/data.hpp"
#include "support/process.hpp"
#include "viewer/viewer_scenes.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace torrt {
namespace {

namespace fs = std::filesystem;

const char* const kChromium = "/usr/bin/chromium";

#define TORRT_REQUIRE_CHROMIUM()                                                                   \
  do {                                                                                             \
    if (!fs::exists(kChromium))                                                                    \
      GTEST_SKIP() << kChromium << " not found: the browser test needs Chromium "                  \
                   << "(apt-get install -y chromium, or scripts/install-deps.sh)";                \
  } while (0)

std::string outputDir() {
  const fs::path d = fs::path(TORRT_BINARY_DIR) / "test" / "viewer";
  fs::create_directories(d);
  return d.string();
}

std::string writePage(const SceneHtml& scene, const std::string& name) {
  const std::string path = outputDir() + "/" + name + ".html";
  std::ofstream(path, std::ios::binary) << sceneHtml(scene);
  return path;
}

/// Headless Chromium with software WebGL (SwiftShader), offline and with a fresh profile.
std::string chromium(const std::string& mode_flags, const std::string& page) {
  const std::string profile = test::tempDir("chromium_profile");
  return std::string("timeout 180 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader"
         " --disable-quic --no-first-run --disable-background-networking --disable-component-update"
         " --disable-sync --user-data-dir='" + profile + "' --window-size=1000,700"
         " --virtual-time-budget=10000 " + mode_flags + " 'file://" + page + "'";
}

struct RenderStatus {
  std::string status, errors, raw, dom;
  long map_pixels = -1, other_pixels = -1;
  std::vector<long> line_pixels;
};

RenderStatus renderPage(const std::string& page) {
  const test::CommandResult r = test::runCommand(chromium("--dump-dom", page));
  EXPECT_EQ(r.code, 0) << r.err;
  RenderStatus s;
  s.dom = r.out;
  std::smatch m;
  if (!std::regex_search(r.out, m, std::regex("<pre id=\"render-status\">([^<]*)</pre>"))) {
    ADD_FAILURE() << "no #render-status in the dumped DOM; stderr:\n" << r.err;
    return s;
  }
  s.raw = m[1];
  std::printf("%s: %s\n", page.c_str(), s.raw.c_str());
  auto field = [&](const std::string& re) {
    std::smatch f;
    return std::regex_search(s.raw, f, std::regex(re)) ? std::string(f[1]) : std::string();
  };
  s.status = field("\"status\":\"([^\"]*)\"");
  s.errors = field("\"errors\":\\[(.*)\\]");
  const std::string map = field("\"map_pixels\":([0-9]+)"), other = field("\"other_pixels\":([0-9]+)");
  if (!map.empty()) s.map_pixels = std::stol(map);
  if (!other.empty()) s.other_pixels = std::stol(other);
  const std::string lines = field("\"line_pixels\":\\[([0-9,]*)\\]");
  std::smatch n;
  for (auto it = lines.cbegin(); std::regex_search(it, lines.cend(), n, std::regex("[0-9]+")); it = n.suffix().first)
    s.line_pixels.push_back(std::stol(n[0]));
  return s;
}

TEST(SceneHtmlPage, ReferencesNoUrl) {
  const std::string html = sceneHtml(test::fullScene());
  for (const char* bad : {"http:", "https:", "//cdn", "<script src", "src=", "href=", "@import", "url("})
    EXPECT_EQ(html.find(bad), std::string::npos) << "the page references '" << bad << "'";
}

/// The page drew without script errors, with at least min_map map pixels and min_line pixels of
/// its one polyline.
void expectDrawn(const RenderStatus& s, long min_map, long min_line) {
  EXPECT_EQ(s.status, "ok") << s.raw;
  EXPECT_EQ(s.errors, "") << s.raw;
  EXPECT_GE(s.map_pixels, min_map) << s.raw;
  ASSERT_EQ(s.line_pixels.size(), 1u) << s.raw;
  EXPECT_GE(s.line_pixels[0], min_line) << s.raw;
}

TEST(SceneHtmlBrowser, DrawsTheMapAndTheRedPath) {
  TORRT_REQUIRE_CHROMIUM();
  // The view is 1000 x 557 pixels: the map covers a large part of it, the 5 px path a few thousand.
  expectDrawn(renderPage(writePage(test::boxScene(), "box_scene")), 50'000, 1'000);
}

TEST(SceneHtmlBrowser, EmptyMapDrawsNoMapPixels) {
  TORRT_REQUIRE_CHROMIUM();
  SceneHtml scene = test::boxScene();
  scene.map_points_m.clear();
  const RenderStatus s = renderPage(writePage(scene, "no_map"));
  expectDrawn(s, 0, 1'000);
  EXPECT_EQ(s.map_pixels, 0) << s.raw;
}

TEST(SceneHtmlBrowser, DrawsZonesAndFlightsWithoutScriptErrors) {
  TORRT_REQUIRE_CHROMIUM();
  SceneHtml scene = test::fullScene();
  scene.title = "full <scene> & \"title\"";
  scene.polylines.front().name = "<b>red</b> & path";
  const std::string page = writePage(scene, "full_scene");
  const RenderStatus s = renderPage(page);
  expectDrawn(s, 20'000, 500);  // the zone's translucent walls tint part of the map
  EXPECT_GT(s.other_pixels, 1'000) << "the flight and the zone should add pixels of their own colours: " << s.raw;
  // Names reach the DOM as text, not markup.
  EXPECT_NE(s.dom.find("<title>full &lt;scene&gt; &amp; \"title\"</title>"), std::string::npos);
  EXPECT_NE(s.dom.find("&lt;b&gt;red&lt;/b&gt; &amp; path"), std::string::npos);
  EXPECT_EQ(s.dom.find("<b>red"), std::string::npos);

  const std::string png = outputDir() + "/full_scene.png";
  fs::remove(png);
  const test::CommandResult r = test::runCommand(chromium("--screenshot='" + png + "'", page));
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string bytes = test::slurp(png);
  ASSERT_GT(bytes.size(), 8u) << "no screenshot at " << png;
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace torrt
