// What the apps promise at exit, in one table: every app's --help prints the same exit-code table,
// and README.md's "Exit codes" table says the same (code, name, meaning), row for row.
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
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
  const std::vector<std::string> names = {"ok",           "internal_error", "usage_error",     "file_error",
                                          "no_result",    "map_unusable",   "out_of_memory",   "margin_violated",
                                          "collided",     "outside_known_map", "battery_exhausted", "retry_limit"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(std::get<0>(documented[i]), static_cast<int>(i));
    EXPECT_EQ(std::get<1>(documented[i]), names[i]);
  }
}
