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

namespace torrt::test {
/// True when $TORRT_REQUIRE_DATA is set and not "0" (CI sets it, .ci/run): then a missing real
/// map fails the test that needs it instead of skipping it.
bool dataRequired();
/// "" when `name` (a file or folder in the real-map folder; "" for the folder itself) exists,
/// else a message naming what is missing.
std::string missingData(const std::string& name = "");
}  // namespace torrt::test

/// Skips the current test (fails it under TORRT_REQUIRE_DATA=1) with a message naming the
/// missing file or folder when `name` is not in the real-map folder ("" for the folder itself).
#define TORRT_REQUIRE_DATA_FILE(name)                                                       \
  do {                                                                                      \
    const std::string torrt_missing_data_ = ::torrt::test::missingData(name);               \
    if (!torrt_missing_data_.empty()) {                                                     \
      if (::torrt::test::dataRequired()) {                                                  \
        GTEST_FAIL() << torrt_missing_data_ << " (TORRT_REQUIRE_DATA is set: no skipping)"; \
      } else {                                                                              \
        GTEST_SKIP() << torrt_missing_data_;                                                \
      }                                                                                     \
    }                                                                                       \
  } while (0)

/// Skips the current test with a clear message when the real maps are absent (fails it under
/// TORRT_REQUIRE_DATA=1).
#define TORRT_REQUIRE_REAL_MAPS() TORRT_REQUIRE_DATA_FILE("")
