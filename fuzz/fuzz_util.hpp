#pragma once
// The loaders take paths: each input is written to a per-process scratch file first.
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace torrt::fuzz {

inline std::string scratchFile(const std::string& ext, const std::uint8_t* data, std::size_t size) {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = std::string(dir) + "/torrt_fuzz_" + std::to_string(getpid()) + ext;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace torrt::fuzz
