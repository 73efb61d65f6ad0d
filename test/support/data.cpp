#include "support/data.hpp"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;

namespace torrt::test {

std::string dataDir() {
  const char* env = std::getenv("TORRT_DATA_DIR");
  std::string dir = env && *env ? env : TORRT_DATA_DIR_DEFAULT;
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : std::string();
}

std::string dataFile(const std::string& name) {
  const std::string d = dataDir();
  return d.empty() ? std::string() : (fs::path(d) / name).string();
}

std::string tempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  fs::path p = fs::temp_directory_path() /
               ("torrt_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace torrt::test
