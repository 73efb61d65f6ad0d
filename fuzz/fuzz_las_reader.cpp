// Fuzzes the LAS reader: the input is the file. Any torrt::Error is an expected rejection;
// anything else (a crash, a sanitizer report, another exception type, a hang) is a bug, and so is
// a result that breaks what readLas promises.
#include "fuzz_util.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/las.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = torrt::fuzz::scratchFile(".las", data, size);
  try {
    torrt::LasReadOptions options;
    options.drop_classes = {2};
    const torrt::LasCloud c = torrt::readLas(path, options);
    if (c.points.size() != c.classes.size()) __builtin_trap();
    std::uint64_t kept = 0, dropped = 0;
    for (int k = 0; k < 256; ++k) {
      kept += c.kept_by_class[k];
      dropped += c.dropped_by_class[k];
    }
    if (kept != c.points.size() || kept + dropped + c.non_finite_dropped != c.info.header.point_count) __builtin_trap();
    for (const auto& p : c.points)
      if (!p.allFinite()) __builtin_trap();  // the reader promises finite points only
    const double h = c.info.crs.horizontal_unit_to_m, v = c.info.crs.vertical_unit_to_m;
    if (!(h > 0) || !(v > 0) || !std::isfinite(h) || !std::isfinite(v)) __builtin_trap();
  } catch (const torrt::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
