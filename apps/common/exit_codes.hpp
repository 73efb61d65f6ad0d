#pragma once
// What the apps promise at exit: one table of exit codes, each with the status name the outputs
// use and its meaning. `--help` prints it and README.md's "Exit codes" table copies it (a ctest
// compares the two). Codes marked reserved are assigned now, so their numbers never move, but no
// app returns them yet.
#include <string>
#include <vector>

namespace torrt::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitUsage = 2,
  kExitFile = 3,
  kExitNoResult = 4,
  kExitMapUnusable = 5,
  kExitOutOfMemory = 6,
  kExitMarginViolated = 7,
  kExitCollided = 8,
  kExitOutsideKnownMap = 9,
  kExitBatteryExhausted = 10,
  kExitRetryLimit = 11,
};

struct ExitCodeInfo {
  ExitCode code;
  const char* name;     ///< the status name, snake_case
  const char* meaning;  ///< one line, as in the README table
  bool reserved;        ///< assigned but not returned yet
};

/// Every exit code, in increasing order.
const std::vector<ExitCodeInfo>& exitCodes();

/// The "exit codes:" section of every app's --help: one line per code, "  <code>  <name>  <meaning>".
std::string exitCodesHelp();

}  // namespace torrt::cli
