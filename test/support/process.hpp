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
/// The whole content of a file ("" if it cannot be read).
std::string slurp(const std::string& path);

}  // namespace torrt::test
