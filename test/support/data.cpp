#include "support/data.hpp"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>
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

bool dataRequired() {
  const char* env = std::getenv("TORRT_REQUIRE_DATA");
  return env && *env && std::string(env) != "0";
}

std::string missingData(const std::string& name) {
  const std::string d = dataDir();
  if (d.empty()) {
    const char* env = std::getenv("TORRT_DATA_DIR");
    const std::string where = env && *env ? env : TORRT_DATA_DIR_DEFAULT;
    return "real maps not found: no folder " + where + " (set TORRT_DATA_DIR or place them in ../shared/maps)" +
           (name.empty() ? std::string() : "; this test needs " + name);
  }
  if (name.empty()) return "";
  const fs::path f = fs::path(d) / name;
  std::error_code ec;
  return fs::exists(f, ec) ? std::string() : "real map file not found: " + f.string();
}

namespace {
/// The directories tempDir() made, removed when the test program that made them ends (not by a
/// forked child that exits); TORRT_KEEP_TEST_DIRS=1 keeps them, to look at a failure's files.
class MadeDirs {
 public:
  void add(const fs::path& p) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(p);
  }
  ~MadeDirs() {
    const char* keep = std::getenv("TORRT_KEEP_TEST_DIRS");
    if ((keep && *keep && std::string(keep) != "0") || ::getpid() != owner_) return;
    std::error_code ec;
    for (const fs::path& d : dirs_) fs::remove_all(d, ec);
  }

 private:
  const pid_t owner_ = ::getpid();
  std::mutex mutex_;
  std::vector<fs::path> dirs_;
};
MadeDirs& madeDirs() {
  static MadeDirs dirs;
  return dirs;
}
}  // namespace

std::string tempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  fs::path p = fs::temp_directory_path() /
               ("torrt_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  madeDirs().add(p);
  return p.string();
}

}  // namespace torrt::test
