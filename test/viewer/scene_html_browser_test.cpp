// scene.html in a real browser: headless Chromium (software WebGL) opens the page from disk, the
// page draws, reads its own pixels back and reports what it saw in #render-status, which the
// test reads from --dump-dom. The same render's screenshot (<build>/test/viewer/*.png, for a
// person to look at too) is decoded and its pixels counted by the test. Chromium's network log
// shows every request the page made (there must be none). The pages torrt_plan and torrt_fly
// write for the README's first command are rendered the same way.
#include "torrt/io/scene_html.hpp"

#include "support/data.hpp"
#include "support/process.hpp"
#include "viewer/viewer_scenes.hpp"
#if TORRT_HAVE_ZLIB
#include "viewer/png_pixels.hpp"
#endif

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace torrt {
namespace {

namespace fs = std::filesystem;

const char* const kChromium = "/usr/bin/chromium";

#define TORRT_REQUIRE_CHROMIUM()                                                   \
  do {                                                                             \
    if (!fs::exists(kChromium))                                                    \
      GTEST_SKIP() << kChromium << " not found: the browser test needs Chromium "  \
                   << "(apt-get install -y chromium, or scripts/install-deps.sh)"; \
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

/// Headless Chromium with software WebGL (SwiftShader), with a fresh profile; with net_log, its
/// network log goes to that file.
std::string chromium(const std::string& mode_flags, const std::string& page, const std::string& net_log = "") {
  const std::string profile = test::tempDir("chromium_profile");
  return std::string("timeout 180 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader"
         " --disable-quic --no-first-run --disable-background-networking --disable-component-update"
         " --disable-sync --user-data-dir='" +
         profile +
         "' --window-size=1000,700"
         " --virtual-time-budget=10000 " +
         (net_log.empty() ? "" : "--log-net-log='" + net_log + "' ") + mode_flags + " 'file://" + page + "'";
}

/// The URLs of the network requests a file:// page made, from Chromium's network log (one event
/// a line; the page's requests carry its file:// isolation key, the browser's own do not).
std::vector<std::string> pageRequests(const std::string& net_log) {
  std::vector<std::string> urls;
  std::istringstream in(test::slurp(net_log));
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("\"network_isolation_key\":\"file://") == std::string::npos) continue;
    const std::string key = "\"url\":\"";
    const auto b = line.find(key);
    if (b == std::string::npos) continue;
    const auto e = line.find('"', b + key.size());
    urls.push_back(line.substr(b + key.size(), e - b - key.size()));
  }
  return urls;
}

/// What the screenshot shows, counted by the test itself from the PNG's pixels (not by the page).
struct ScreenCount {
  bool read = false;
  std::string error;
  long background = 0, first_line = 0, map = 0, flight = 0, total = 0;
};

struct RenderStatus {
  std::string status, errors, raw, dom, resources;
  long map_pixels = -1, flight_pixels = -1, other_pixels = -1;
  std::vector<long> line_pixels;
  std::vector<std::string> requests;  ///< from the network log
  bool net_log_written = false;
  ScreenCount screen;
};

/// The page's palette as the viewer documents it (src/io/scene_html_gl.js, _view.js).
ScreenCount countScreenshot(const std::string& png, const std::vector<int>& first_line_rgb) {
  ScreenCount c;
#if TORRT_HAVE_ZLIB
  const test::PngImage img = test::decodePng(test::slurp(png));
  if (!img.error.empty()) {
    c.error = png + ": " + img.error;
    return c;
  }
  using test::Rgb;
  const std::vector<test::ColorClass> classes = {
      {{Rgb{21, 23, 28}}, 4},
      {{Rgb{first_line_rgb[0], first_line_rgb[1], first_line_rgb[2]}}, 16},
      {test::rampSamples({{48, 48, 106}, {42, 127, 168}, {79, 179, 154}, {200, 200, 106}, {240, 240, 224}}), 10},
      {test::rampSamples({{40, 11, 84}, {150, 30, 130}, {235, 95, 50}, {250, 230, 40}}), 10}};
  const std::vector<long> n = test::countPixels(img, classes);
  c.read = true;
  c.background = n[0];
  c.first_line = n[1];
  c.map = n[2];
  c.flight = n[3];
  c.total = static_cast<long>(img.width) * img.height;
  std::printf("%s: %d x %d, background %ld, first line %ld, map %ld, flight %ld\n", png.c_str(), img.width, img.height,
              c.background, c.first_line, c.map, c.flight);
#else
  (void)png;
  (void)first_line_rgb;
  c.error = "built without zlib: the screenshot's pixels are not counted";
#endif
  return c;
}

/// One headless render of `page`: its DOM (with #render-status), its network log and a
/// screenshot at <build>/test/viewer/<shot>.png, whose pixels are counted with the colour of
/// the page's first line (the red RRT path by default).
RenderStatus renderPage(const std::string& page, const std::string& shot,
                        const std::vector<int>& first_line_rgb = {255, 60, 60}) {
  const std::string net_log = test::tempDir("chromium_net") + "/net.json";
  const std::string png = outputDir() + "/" + shot + ".png";
  fs::remove(png);
  const test::CommandResult r = test::runCommand(chromium("--dump-dom --screenshot='" + png + "'", page, net_log));
  EXPECT_EQ(r.code, 0) << r.err;
  RenderStatus s;
  s.dom = r.out;
  s.screen = countScreenshot(png, first_line_rgb);
  s.net_log_written = test::slurp(net_log).find("\"events\"") != std::string::npos;
  s.requests = pageRequests(net_log);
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
  s.resources = field("\"resources\":\\[([^\\]]*)\\]");
  const std::string map = field("\"map_pixels\":([0-9]+)"), other = field("\"other_pixels\":([0-9]+)");
  const std::string flight = field("\"flight_pixels\":([0-9]+)");
  if (!map.empty()) s.map_pixels = std::stol(map);
  if (!flight.empty()) s.flight_pixels = std::stol(flight);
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

/// The page drew without script errors and loaded nothing, with at least min_map map pixels and
/// min_line pixels of its first polyline (of `lines`), both in its own count of its canvas and
/// in the test's count of the screenshot (where the panel hides part of the canvas: half).
void expectDrawn(const RenderStatus& s, long min_map, long min_line, std::size_t lines = 1) {
  if (s.screen.read) {
    EXPECT_GE(s.screen.map, min_map / 2) << "map pixels on screen";
    EXPECT_GE(s.screen.first_line, min_line / 2) << "first-line pixels on screen";
    EXPECT_GT(s.screen.background, s.screen.total / 4) << "the background should show around the scene";
  } else {
    std::printf("screenshot not counted: %s\n", s.screen.error.c_str());
  }
  EXPECT_EQ(s.status, "ok") << s.raw;
  EXPECT_EQ(s.errors, "") << s.raw;
  EXPECT_EQ(s.resources, "") << "the page loaded resources: " << s.raw;
  EXPECT_TRUE(s.net_log_written) << "Chromium wrote no network log";
  for (const std::string& u : s.requests) ADD_FAILURE() << "the page requested " << u;
  EXPECT_GE(s.map_pixels, min_map) << s.raw;
  ASSERT_EQ(s.line_pixels.size(), lines) << s.raw;
  EXPECT_GE(s.line_pixels[0], min_line) << s.raw;
}

TEST(SceneHtmlBrowser, DrawsTheMapAndTheRedPath) {
  TORRT_REQUIRE_CHROMIUM();
  // The view is 1000 x 557 pixels: the map covers a large part of it, the 5 px path a few thousand.
  expectDrawn(renderPage(writePage(test::boxScene(), "box_scene"), "box_scene"), 50'000, 1'000);
}

TEST(SceneHtmlBrowser, EmptyMapDrawsNoMapPixels) {
  TORRT_REQUIRE_CHROMIUM();
  SceneHtml scene = test::boxScene();
  scene.map_points_m.clear();
  const RenderStatus s = renderPage(writePage(scene, "no_map"), "no_map");
  expectDrawn(s, 0, 1'000);
  EXPECT_EQ(s.map_pixels, 0) << s.raw;
  // On screen only the legend's height-ramp swatch (28 x 10 px) has map colours.
  if (s.screen.read) {
    EXPECT_LT(s.screen.map, 2'000);
  }
}

TEST(SceneHtmlBrowser, DrawsZonesAndFlightsWithoutScriptErrors) {
  TORRT_REQUIRE_CHROMIUM();
  SceneHtml scene = test::fullScene();
  scene.title = "full <scene> & \"title\"";
  scene.polylines.front().name = "<b>red</b> & path";
  const std::string page = writePage(scene, "full_scene");
  const RenderStatus s = renderPage(page, "full_scene");
  expectDrawn(s, 20'000, 500);  // the zone's translucent walls tint part of the map
  EXPECT_GT(s.flight_pixels, 500) << "the flight should be drawn in its value colours: " << s.raw;
  EXPECT_GT(s.other_pixels, 500) << "the zone should add pixels of its own colour: " << s.raw;
  // Names reach the DOM as text, not markup.
  EXPECT_NE(s.dom.find("<title>full &lt;scene&gt; &amp; \"title\"</title>"), std::string::npos);
  EXPECT_NE(s.dom.find("&lt;b&gt;red&lt;/b&gt; &amp; path"), std::string::npos);
  EXPECT_EQ(s.dom.find("<b>red"), std::string::npos);
  if (s.screen.read) {
    EXPECT_GT(s.screen.flight, 250) << "flight pixels on screen";
  }
}

TEST(SceneHtmlBrowser, NetworkLogCatchesAPageThatLoadsSomething) {
  TORRT_REQUIRE_CHROMIUM();
  // The control for the "loaded nothing" checks: a page that does load something is caught.
  const std::string page = outputDir() + "/fetches.html";
  std::ofstream(page, std::ios::binary) << "<!DOCTYPE html><html><body><img src=\"http://example.invalid/x.png\">"
                                           "</body></html>\n";
  const std::string net_log = test::tempDir("chromium_net") + "/net.json";
  const test::CommandResult r = test::runCommand(chromium("--dump-dom", page, net_log));
  EXPECT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> urls = pageRequests(net_log);
  EXPECT_NE(std::find(urls.begin(), urls.end(), "http://example.invalid/x.png"), urls.end())
      << "the network log does not show the page's request";
}

/// The README's first command (scripts/setup.sh): plan case 1 on the embedded campus, export
/// the map, fly with it; then scene.html and flight.html open offline and show the scene.
TEST(SceneHtmlBrowser, PlanAndFlyPagesShowTheScene) {
  TORRT_REQUIRE_CHROMIUM();
  const std::string dir = test::tempDir("viewer_apps") + "/run";
  const std::string bin = std::string(TORRT_BINARY_DIR) + "/apps/";
  const test::CommandResult plan =
      test::runCommand("'" + bin + "torrt_plan' --max-time 600 --preset 1 --quiet --out '" + dir + "' --export-map '" +
                       dir + "/campus.ply'");
  ASSERT_EQ(plan.code, 0) << plan.err;
  const test::CommandResult fly =
      test::runCommand("'" + bin + "torrt_fly' --trajectory '" + dir + "' --map '" + dir + "/campus.ply' --quiet");
  ASSERT_EQ(fly.code, 0) << fly.err;

  const RenderStatus scene = renderPage(dir + "/scene.html", "campus_scene");
  // Three lines: RRT path (red), waypoints (blue), trajectory (green).
  expectDrawn(scene, 50'000, 300, 3);  // the campus covers about a sixth of the view
  EXPECT_GT(scene.line_pixels[2], 300) << scene.raw;
  EXPECT_NE(scene.dom.find("RRT path length"), std::string::npos);

  const RenderStatus flight = renderPage(dir + "/flight.html", "campus_flight", {40, 220, 40});
  expectDrawn(flight, 50'000, 0, 1);  // the planned line lies under the flown one
  EXPECT_GT(flight.flight_pixels, 500) << flight.raw;
  if (flight.screen.read) {
    EXPECT_GT(flight.screen.flight, 250) << "flight pixels on screen";
  }
  EXPECT_NE(flight.dom.find("flown min clearance"), std::string::npos);
  EXPECT_NE(flight.dom.find("id=\"timebar\">"), std::string::npos) << "the time slider is hidden";
}

}  // namespace
}  // namespace torrt
