// What the apps promise at exit, in one table: every app's --help prints the same exit-code table,
// and README.md's "Exit codes" table says the same (code, name, meaning), row for row.
#include "support/data.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using Row = std::tuple<int, std::string, std::string>;  // code, name, meaning

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

bool allDigits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

/// The rows after the "exit codes:" line of a --help text: "  <code>  <name>  <meaning>".
/// (Plain parsing, no std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.)
std::vector<Row> helpTable(const std::string& help) {
  std::vector<Row> rows;
  const auto at = help.find("\nexit codes:\n");
  if (at == std::string::npos) return rows;
  std::istringstream in(help.substr(at + 13));
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || (l[0] != ' ' && l[0] != '\t')) break;
    std::istringstream fields(l);
    std::string code, name, meaning;
    fields >> code >> name;
    std::getline(fields, meaning);
    if (!allDigits(code) || name.empty() || trim(meaning).empty()) break;
    rows.emplace_back(std::stoi(code), name, trim(meaning));
  }
  return rows;
}

/// The rows of the first table under README.md's "## Exit codes" heading: "| code | `name` | meaning |".
std::vector<Row> readmeTable(const std::string& readme) {
  std::vector<Row> rows;
  const auto at = readme.find("\n## Exit codes");
  if (at == std::string::npos) return rows;
  std::istringstream in(readme.substr(at + 1));
  bool in_table = false;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("## ", 0) == 0 && in_table) break;
    // "| 0 | `ok` | success |": cells between the bars.
    std::vector<std::string> cells;
    if (!l.empty() && l[0] == '|' && l.back() == '|') {
      std::size_t from = 1;
      for (std::size_t bar = l.find('|', from); bar != std::string::npos; bar = l.find('|', from)) {
        cells.push_back(trim(l.substr(from, bar - from)));
        from = bar + 1;
      }
    }
    const bool row = cells.size() == 3 && allDigits(cells[0]) && cells[1].size() > 2 && cells[1].front() == '`' &&
                     cells[1].back() == '`';
    if (row) {
      in_table = true;
      rows.emplace_back(std::stoi(cells[0]), cells[1].substr(1, cells[1].size() - 2), cells[2]);
    } else if (in_table && l.rfind("|", 0) != 0) {
      break;
    }
  }
  return rows;
}

}  // namespace

TEST(ExitCodes, ReadmeTableMatchesTheCodeTable) {
  const std::string readme = torrt::test::slurp(TORRT_SOURCE_DIR "/README.md");
  ASSERT_FALSE(readme.empty());
  const std::vector<Row> documented = readmeTable(readme);
  ASSERT_GE(documented.size(), 6u) << "no exit-code table under '## Exit codes' in README.md";
  for (const char* app : {"torrt_plan", "torrt_fly", "torrt_bench"}) {
    const std::string bin = TORRT_BINARY_DIR "/apps/" + std::string(app);
    if (!std::filesystem::exists(bin)) continue;
    const auto r = torrt::test::runCommand("'" + bin + "' --help");
    ASSERT_EQ(r.code, 0) << app << ": " << r.err;
    const std::vector<Row> printed = helpTable(r.out);
    ASSERT_FALSE(printed.empty()) << app << " --help has no exit-code table:\n" << r.out;
    ASSERT_EQ(printed.size(), documented.size()) << app;
    for (std::size_t i = 0; i < printed.size(); ++i) EXPECT_EQ(printed[i], documented[i]) << app << " row " << i;
  }
}

TEST(ExitCodes, EstablishedCodesKeepTheirNumbers) {
  const std::vector<Row> documented = readmeTable(torrt::test::slurp(TORRT_SOURCE_DIR "/README.md"));
  ASSERT_GE(documented.size(), 12u);
  const std::vector<std::string> names = {"ok",        "internal_error",    "usage_error",       "file_error",
                                          "no_result", "map_unusable",      "out_of_memory",     "margin_violated",
                                          "collided",  "outside_known_map", "battery_exhausted", "retry_limit"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(std::get<0>(documented[i]), static_cast<int>(i));
    EXPECT_EQ(std::get<1>(documented[i]), names[i]);
  }
}

namespace {

/// A binary PLY of a floor (class 2), a wall (class 6) and two noise points (7, 18) far above;
/// with `classes` false the same points without the classification property.
std::string classedPly(const std::string& path, bool classes, std::size_t& floor, std::size_t& wall) {
  struct P {
    float x, y, z;
    std::uint8_t c;
  };
  std::vector<P> pts;
  for (int i = 0; i <= 120; ++i)
    for (int j = 0; j <= 60; ++j) pts.push_back({i * 0.5f, j * 0.5f, 0.0f, 2});
  floor = pts.size();
  for (int k = 0; k < 25; ++k)
    for (int y = 0; y < 30; ++y)
      if (y <= 13 || y >= 17) pts.push_back({30.0f, static_cast<float>(y), k * 0.5f, 6});
  wall = pts.size() - floor;
  pts.push_back({10.0f, 10.0f, 40.0f, 7});
  pts.push_back({20.0f, 5.0f, 45.0f, 18});
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << pts.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << (classes ? "property uchar classification\n" : "") << "end_header\n";
  for (const P& p : pts) {
    out.write(reinterpret_cast<const char*>(&p.x), 12);
    if (classes) out.write(reinterpret_cast<const char*>(&p.c), 1);
  }
  return path;
}

/// The integer after `"key": ` in a JSON text (-1 if absent).
long long jsonInt(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::stoll(json.substr(at + key.size() + 4));
}

}  // namespace

// A PLY that carries a classification is filtered by --classes as LAS is (exit 0, the classes
// recorded in analysis.json as for LAS); one without it is a file problem (exit 3) naming the
// file and what it lacks.
TEST(ExitCodes, PlyClassesFilterLikeLasAndAMissingClassificationIsAFileError) {
  const std::string dir = torrt::test::tempDir("ply_classes_cli");
  std::size_t floor = 0, wall = 0;
  const std::string ply = classedPly(dir + "/scene.ply", true, floor, wall);
  const std::string q = " --analyze-only --quiet --out '" + dir;
  const auto def = torrt::test::runCommand(torrt::test::torrtPlanCommand("--map '" + ply + "'" + q + "/def'"));
  ASSERT_EQ(def.code, 0) << def.err;
  const std::string dj = torrt::test::slurp(dir + "/def/analysis.json");
  EXPECT_EQ(jsonInt(dj, "class_dropped"), 2) << dj;  // noise 7 and 18, by default
  EXPECT_NE(dj.find("\"classes_requested\": false"), std::string::npos) << dj;
  EXPECT_NE(dj.find("dropped {7: 1, 18: 1}"), std::string::npos) << dj;
  const auto two =
      torrt::test::runCommand(torrt::test::torrtPlanCommand("--map '" + ply + "' --classes 2" + q + "/two'"));
  ASSERT_EQ(two.code, 0) << two.err;
  const std::string tj = torrt::test::slurp(dir + "/two/analysis.json");
  EXPECT_EQ(jsonInt(tj, "class_dropped"), static_cast<long long>(wall + 2)) << tj;
  EXPECT_NE(tj.find("\"classes_requested\": true"), std::string::npos) << tj;
  EXPECT_NE(tj.find("kept classes {2: " + std::to_string(floor) + "}"), std::string::npos) << tj;
  const std::string plain = classedPly(dir + "/plain.ply", false, floor, wall);
  const auto bad =
      torrt::test::runCommand(torrt::test::torrtPlanCommand("--map '" + plain + "' --classes 2" + q + "/bad'"));
  EXPECT_EQ(bad.code, 3) << bad.err;
  EXPECT_NE(
      torrt::test::lastErrorLine(bad.err, "torrt_plan")
          .find(plain + ": a class filter was requested, but this PLY file has no vertex property 'classification' "
                        "(vertex properties: x, y, z)"),
      std::string::npos)
      << bad.err;
}
