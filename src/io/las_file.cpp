// Small helpers of the LAS reader.
#include "las_detail.hpp"

#include "torrt/core/error.hpp"

#include <cstring>

namespace torrt::las_detail {

std::string fixedString(const std::uint8_t* p, std::size_t n) {
  std::size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

void fail(const std::string& path, const std::string& what) { throw IoError(path + ": " + what); }

}  // namespace torrt::las_detail
