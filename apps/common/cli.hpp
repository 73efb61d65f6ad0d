#pragma once
// Shared command-line plumbing for the torrt apps: a small declarative flag parser, typed value
// parsing with one-line errors that name the flag and the value, a flat YAML-subset config file
// reader (`key: value` lines, '#' comments; keys are the long flag names), and the one runMain
// that maps exceptions to the exit codes of common/exit_codes.hpp.
#include "common/exit_codes.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/types.hpp"
#include "torrt/core/json.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace torrt::cli {

/// Thrown for usage errors; main() prints "torrt_x: error: <what>" and exits with kExitUsage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string name;        ///< without the leading "--"
  std::string value_name;  ///< empty for a boolean switch
  std::string help;
  bool repeatable = false;  ///< may be given several times (command line, or several config lines)
};

class Args {
 public:
  Args(std::string program, std::vector<FlagSpec> specs);
  /// Parses argv; throws UsageError on unknown flags, missing values, repeated flags (except
  /// repeatable ones, whose values str() returns joined by '\n' and all() returns one by one).
  void parse(int argc, char** argv);
  /// Adds values from a config file for flags not given on the command line.
  void mergeConfigFile(const std::string& path);

  bool has(const std::string& name) const;
  std::string str(const std::string& name, const std::string& def = "") const;
  /// Every value of a repeatable flag, in the order given (empty if not given).
  std::vector<std::string> all(const std::string& name) const;
  double num(const std::string& name, double def) const;
  std::optional<double> optNum(const std::string& name) const;
  std::uint64_t u64(const std::string& name, std::uint64_t def) const;
  Vec3 vec3(const std::string& name) const;
  /// The flag list of --help.
  std::string help() const;
  const std::string& program() const { return program_; }
  /// Where a value came from, for errors about it: "" for the command line, else
  /// " (--NAME from config FILE line N; a relative path is relative to the working directory)".
  std::string originNote(const std::string& name) const;
  /// Every value given (command line or config), in flag order, for echoing into outputs.
  std::vector<std::pair<std::string, std::string>> given() const;

 private:
  const FlagSpec* find(const std::string& name) const;
  std::string program_;
  std::vector<FlagSpec> specs_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> origin_;  ///< config values: "FILE line N"
};

/// Runs `f` (a file load for the flag `name`) and adds args.originNote(name) to its IoError or
/// MapError, so that an error about a path from the config file says so.
template <typename F>
auto withOrigin(const Args& args, const std::string& name, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const IoError& e) {
    throw IoError(e.what() + args.originNote(name));
  } catch (const MapError& e) {
    throw MapError(e.what() + args.originNote(name));
  }
}

/// Runs an app's body and maps every exception to its documented exit code, printing one line
/// "<program>: error: <what>" on stderr: UsageError / InvalidArgument -> kExitUsage, IoError /
/// MapError -> kExitFile, std::bad_alloc -> kExitOutOfMemory, anything else -> kExitInternal (a bug).
int runMain(const char* program, int (*body)(int, char**), int argc, char** argv);

/// The whole --help text: `usage`, the flags, the app's output files and the exit codes.
std::string helpText(const std::string& usage, const Args& args);

/// The values given on the command line or in the config, as a JSON object (echoed into outputs).
Json givenJson(const Args& args);

/// Wall-clock seconds since t0 (for the "timing" objects only).
double secondsSince(std::chrono::steady_clock::time_point t0);

/// Parses a finite decimal double; throws UsageError "--flag: 'text' is not a decimal number" (hex,
/// trailing garbage, empty) or "... is not a finite number" (inf, nan, beyond double's range).
double parseNumber(const std::string& flag, const std::string& text);
/// Parses "x,y,z".
Vec3 parseVec3(const std::string& flag, const std::string& text);
/// Parses "xmin,ymin,zmin,xmax,ymax,zmax" (min < max on every axis).
Aabb parseBox(const std::string& flag, const std::string& text);

}  // namespace torrt::cli
