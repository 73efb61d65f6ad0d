#pragma once
// Where the real maps are: $TORRT_DATA_DIR, else ../shared/maps beside the source tree.
#include <string>

namespace torrt::test {

/// The real-map folder, or "" if it does not exist.
std::string dataDir();
/// Full path of a file in the real-map folder ("" if the folder is absent).
std::string dataFile(const std::string& name);
/// A fresh empty temporary directory for a test, removed with everything in it when the test
/// program ends (kept with TORRT_KEEP_TEST_DIRS=1).
std::string tempDir(const std::string& tag);

}  // namespace torrt::test

/// Skips the current test with a clear message when the real maps are absent.
#define TORRT_REQUIRE_REAL_MAPS()                                                               \
  do {                                                                                          \
    if (::torrt::test::dataDir().empty())                                                       \
      GTEST_SKIP() << "real maps not found: set TORRT_DATA_DIR or place them in ../shared/maps"; \
  } while (0)
