// What the apps promise at exit, in one table: every app's --help prints the same exit-code table,
// and README.md's "Exit codes" table says the same (code, name, meaning), row for row.
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using Row = std::tuple<int, std::string, std::string>;  // code, name, meaning

/// The rows after the "exit codes:" line of a --help text: "  <code>  <name>  <meaning>".
std::vector<Row> helpTable(const std::string& help) {
  std::vector<Row> rows;
  const auto at = help.find("\nexit codes:\n");
  if (at == std::string::npos) return rows;
  std::istringstream in(help.substr(at + 13));
  const std::regex line(R"(^\s+(\d+)\s+(\S+)\s+(.*\S)\s*$)");
  std::smatch m;
  for (std::string l; std::getline(in, l) && std::regex_match(l, m, line);)
    rows.emplace_back(std::stoi(m[1]), m[2], m[3]);
  return rows;
}

/// The rows of the first table under README.md's "## Exit codes" heading: "| code | `name` | meaning |".
std::vector<Row> readmeTable(const std::string& readme) {
  std::vector<Row> rows;
  const auto at = readme.find("\n## Exit codes");
  if (at == std::string::npos) return rows;
  std::istringstream in(readme.substr(at + 1));
  const std::regex line(R"(^\|\s*(\d+)\s*\|\s*`([^`]+)`\s*\|\s*(.*\S)\s*\|\s*$)");
  std::smatch m;
  bool in_table = false;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("## ", 0) == 0 && in_table) break;
    if (std::regex_match(l, m, line)) {
      in_table = true;
      rows.emplace_back(std::stoi(m[1]), m[2], m[3]);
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
