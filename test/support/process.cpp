#include "support/process.hpp"

#include "support/data.hpp"

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace torrt::test {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string torrtPlanCommand(const std::string& args) {
  const std::string exe = "'" TORRT_BINARY_DIR "/apps/torrt_plan' ";
  return exe + (args.find("--max-time") == std::string::npos ? "--max-time 600 " : "") + args;
}

CommandResult runCommand(const std::string& command) {
  static std::atomic<int> n{0};
  const std::string base = tempDir("cmd") + "/r" + std::to_string(n++);
  const std::string cmd = command + " >'" + base + ".out' 2>'" + base + ".err'";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

}  // namespace torrt::test
