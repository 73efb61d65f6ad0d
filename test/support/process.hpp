#pragma once
// Running the built apps from end-to-end tests.
#include <string>

namespace torrt::test {

struct CommandResult {
  int code = -1;    ///< exit code (-1 if killed by a signal)
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `command` through the shell with stdout and stderr captured to scratch files.
CommandResult runCommand(const std::string& command);
/// The shell command that runs the built torrt_plan with `args`. Unless `args` sets --max-time,
/// the plan's time budget is 600 s, so that its iterations (10^6 by default) bound it and neither
/// a loaded machine nor a fast one changes an outcome of the suite.
std::string torrtPlanCommand(const std::string& args);
/// The whole content of a file ("" if it cannot be read).
std::string slurp(const std::string& path);

}  // namespace torrt::test
