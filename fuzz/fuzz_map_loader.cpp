// Fuzzes every map loader: the first byte picks the format, the rest is the file.
// Any torrt::Error is an expected rejection; anything else (a crash, a sanitizer report, another
// exception type, a hang) is a bug.
#include "fuzz_util.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".ply", ".pcd", ".xyz", ".3dmap", ".csv"};
  const std::string path = torrt::fuzz::scratchFile(kExt[data[0] % 5], data + 1, size - 1);
  try {
    const torrt::RawCloud c = torrt::readPointCloudFile(path);
    for (const auto& p : c.points)
      if (!p.allFinite()) __builtin_trap();  // the loader promises finite points only
  } catch (const torrt::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
