// torrt_fly's bounds on the flight: duration, controller rate and log size are checked up front,
// with one line naming the file or flag and the value, before anything is simulated.
#include "support/data.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

const std::string kFly = TORRT_BINARY_DIR "/apps/torrt_fly";
const char* kHeader = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps\n";

torrt::test::CommandResult fly(const std::string& args) { return torrt::test::runCommand("'" + kFly + "' " + args); }

/// A hover at (0, 0, 10) from t = 0 to t = end_s, `rows` rows.
std::string hoverCsv(const std::string& dir, double end_s, int rows = 2) {
  const std::string path = dir + "/trajectory.csv";
  std::ofstream f(path);
  f << kHeader;
  for (int i = 0; i < rows; ++i) f << end_s * i / (rows - 1) << ",0,0,10,0,0,0,0,0,0,0,0\n";
  return path;
}

}  // namespace

TEST(FlyBounds, OverlongFlightsAreRefusedUpFront) {
  const std::string dir = torrt::test::tempDir("fly_bounds");
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  fs::create_directories(dir + "/ms");
  fs::create_directories(dir + "/long");
  // Millisecond timestamps: a 64.7 s flight written as 64,672 "s".
  const std::string ms_file = hoverCsv(dir + "/ms", 64672.0, 50);
  const std::string long_file = hoverCsv(dir + "/long", 1e6);
  const std::string ok_file = hoverCsv(dir, 10.0);
  const Case cases[] = {
      {"--trajectory '" + ms_file + "'", 3, "t_s spans 64672 s"},
      {"--trajectory '" + long_file + "'", 3, "more than the 7200 s bound"},
      {"--trajectory '" + ok_file + "' --settle-time 1e9", 2, "--settle-time: 1e9 s is above"},
      {"--trajectory '" + ok_file + "' --rate 1e6", 2, "--rate: 1e6 Hz"},
      {"--trajectory '" + ok_file + "' --settle-time 7000 --rate 20000 --log-rate 20000", 2,
       "--log-rate: 20000 Hz over"},
  };
  for (const auto& c : cases) {
    const std::string out = dir + "/never";
    const auto r = fly(c.args + " --quiet --out '" + out + "'");
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST(FlyBounds, MemoryExhaustionIsExitSix) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer aborts on allocation failure instead of throwing std::bad_alloc";
#endif
  // Within the bounds (2 h at 100 Hz: 720,000 log rows, ~0.3 GB) but not within a 200 MB
  // address-space limit: the documented out-of-memory code, not "internal error".
  const std::string dir = torrt::test::tempDir("fly_oom");
  const std::string file = hoverCsv(dir, 7000.0);
  const auto r = torrt::test::runCommand("ulimit -v 200000; '" + kFly + "' --trajectory '" + file +
                                         "' --quiet --out '" + dir + "/never'");
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_NE(r.err.find("torrt_fly: error: out of memory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/never"));
}
