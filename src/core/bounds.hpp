// Library-internal: the bounding box of float points, in the SIMD-friendly form the passes share.
#pragma once

#include "torrt/core/types.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>

namespace torrt::detail {

/// The box of `count` consecutive points (empty for none): four points at a time as twelve
/// floats (x y z x | y z x y | z x y z), whose lanes are folded into x, y and z at the end
/// (plain loops the compiler turns into SIMD). Float minima and maxima: exact.
inline Aabb boxOf(const Vec3f* points, std::size_t count) {
  static_assert(sizeof(Vec3f) == 3 * sizeof(float), "points are packed x, y, z floats");
  if (count == 0) return Aabb();
  const float* xyz = points->data();
  float lo[12], hi[12];
  std::fill(std::begin(lo), std::end(lo), std::numeric_limits<float>::infinity());
  std::fill(std::begin(hi), std::end(hi), -std::numeric_limits<float>::infinity());
  std::size_t k = 0;
  for (; k + 4 <= count; k += 4) {
    const float* f = xyz + 3 * k;
    for (int j = 0; j < 12; ++j) {
      lo[j] = f[j] < lo[j] ? f[j] : lo[j];
      hi[j] = f[j] > hi[j] ? f[j] : hi[j];
    }
  }
  for (; k < count; ++k)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], points[k][a]);
      hi[a] = std::max(hi[a], points[k][a]);
    }
  Aabb box;
  for (int a = 0; a < 3; ++a) {
    box.min_m[a] = std::min({lo[a], lo[a + 3], lo[a + 6], lo[a + 9]});
    box.max_m[a] = std::max({hi[a], hi[a + 3], hi[a + 6], hi[a + 9]});
  }
  return box;
}

}  // namespace torrt::detail
