// The LAS point block: one pass over the mapped records, decoding X/Y/Z and the class and applying
// the class filter.
#include "las_detail.hpp"

#include <cmath>
#include <limits>

namespace torrt {
namespace {

/// Whether every int32 x scale + offset of the header is finite (then no point needs a check).
bool allFinite(const LasHeader& h) {
  const double m = static_cast<double>(std::numeric_limits<std::int32_t>::max()) + 1.0;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(std::abs(h.scale[a]) * m + std::abs(h.offset[a]))) return false;
  return true;
}

template <bool kCheckFinite>
void decode(const std::uint8_t* rec, const LasHeader& h, std::size_t class_byte, std::uint8_t class_mask,
            const std::array<bool, 256>& keep, LasCloud& out) {
  using namespace las_detail;
  const double sx = h.scale.x(), sy = h.scale.y(), sz = h.scale.z();
  const double ox = h.offset.x(), oy = h.offset.y(), oz = h.offset.z();
  // Written through raw pointers into the presized vectors, then cut to the kept count: faster
  // than push_back, whose capacity check stays in the loop.
  out.points.resize(h.point_count);
  out.classes.resize(h.point_count);
  Vec3* points = out.points.data();
  std::uint8_t* classes = out.classes.data();
  std::size_t n = 0;
  for (std::uint64_t i = 0; i < h.point_count; ++i, rec += h.record_length) {
    const std::uint8_t c = rec[class_byte] & class_mask;
    if (!keep[c]) {
      ++out.dropped_by_class[c];
      continue;
    }
    const Vec3 p(i32(rec) * sx + ox, i32(rec + 4) * sy + oy, i32(rec + 8) * sz + oz);
    if (kCheckFinite && !p.allFinite()) {
      ++out.non_finite_dropped;
      continue;
    }
    ++out.kept_by_class[c];
    points[n] = p;
    classes[n++] = c;
  }
  out.points.resize(n);
  out.classes.resize(n);
}

}  // namespace

LasInfo readLasInfo(const std::string& path) {
  const las_detail::MappedFile file(path, false);
  LasInfo info = las_detail::parseLasStructure(path, file.data(), file.size());
  info.crs = las_detail::parseLasCrs(path, file.data(), info);
  return info;
}

LasCloud readLas(const std::string& path, const LasReadOptions& options) {
  const las_detail::MappedFile file(path, true);
  LasCloud out;
  out.info = las_detail::parseLasStructure(path, file.data(), file.size());
  out.info.crs = las_detail::parseLasCrs(path, file.data(), out.info);
  const LasHeader& h = out.info.header;

  std::array<bool, 256> keep{};
  keep.fill(options.keep_classes.empty());
  for (std::uint8_t c : options.keep_classes) keep[c] = true;
  for (std::uint8_t c : options.drop_classes) keep[c] = false;

  // Formats 0-5 keep the class in the low 5 bits of byte 15 (the high bits are flags); 6-10
  // give it the whole of byte 16.
  const bool legacy = h.point_format <= 5;
  const std::uint8_t* rec = file.data() + h.point_data_offset;
  if (allFinite(h))
    decode<false>(rec, h, legacy ? 15 : 16, legacy ? 0x1F : 0xFF, keep, out);
  else
    decode<true>(rec, h, legacy ? 15 : 16, legacy ? 0x1F : 0xFF, keep, out);
  return out;
}

}  // namespace torrt
