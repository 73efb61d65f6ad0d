// Fuzzes the trajectory.csv reader of torrt_fly.
#include "torrt/core/error.hpp"
#include "torrt/io/trajectory_reader.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto samples = torrt::parseTrajectoryCsv(text, "fuzz.csv");
    for (std::size_t i = 1; i < samples.size(); ++i)
      if (!(samples[i].t_s > samples[i - 1].t_s)) __builtin_trap();  // the reader promises increasing time
  } catch (const torrt::Error&) {
  }
  return 0;
}
