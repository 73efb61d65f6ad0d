// The LAS point block: one pass over the mapped records, decoding X/Y/Z and the class and applying
// the class filter.
#include "las_detail.hpp"

#include <algorithm>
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
void decode(const std::uint8_t* rec, std::uint64_t count, const LasHeader& h, std::size_t class_byte,
            std::uint8_t class_mask, const std::array<bool, 256>& keep,
            std::array<std::uint64_t, 256>& dropped_by_class, las_detail::LasPointSink& sink) {
  using namespace las_detail;
  const double sx = h.scale.x(), sy = h.scale.y(), sz = h.scale.z();
  const double ox = h.offset.x(), oy = h.offset.y(), oz = h.offset.z();
  for (std::uint64_t i = 0; i < count; ++i, rec += h.record_length) {
    const std::uint8_t c = rec[class_byte] & class_mask;
    if (!keep[c]) {
      ++dropped_by_class[c];
      continue;
    }
    const Vec3 p(i32(rec) * sx + ox, i32(rec + 4) * sy + oy, i32(rec + 8) * sz + oz);
    sink.add(p, c, !kCheckFinite || p.allFinite());
  }
}

/// Into a LasCloud: finite points and their classes, the rest counted.
class CloudSink final : public las_detail::LasPointSink {
 public:
  explicit CloudSink(LasCloud& out) : out_(out) {}
  void add(const Vec3& p, std::uint8_t c, bool finite) override {
    if (!finite) {
      ++out_.non_finite_dropped;
      return;
    }
    ++out_.kept_by_class[c];
    out_.points.push_back(p);
    out_.classes.push_back(c);
  }

 private:
  LasCloud& out_;
};

}  // namespace

LasInfo readLasInfo(const std::string& path) {
  const las_detail::MappedFile file(path, false, "LAS");
  LasInfo info = las_detail::parseLasStructure(path, file.data(), file.size());
  info.crs = las_detail::parseLasCrs(path, file.data(), info);
  return info;
}

LasCloud readLas(const std::string& path, const LasReadOptions& options) {
  const las_detail::MappedFile file(path, true, "LAS");
  LasCloud out;
  out.info = las_detail::parseLasStructure(path, file.data(), file.size());
  out.info.crs = las_detail::parseLasCrs(path, file.data(), out.info);
  const LasHeader& h = out.info.header;

  out.points.reserve(h.point_count);
  out.classes.reserve(h.point_count);
  CloudSink sink(out);
  las_detail::decodeLasPoints(file.data(), h, options, out.dropped_by_class, sink);
  return out;
}

namespace las_detail {

void decodeLasPoints(const std::uint8_t* file_data, const LasHeader& h, const LasReadOptions& options,
                     std::array<std::uint64_t, 256>& dropped_by_class, LasPointSink& sink, std::uint64_t first,
                     std::uint64_t last) {
  std::array<bool, 256> keep{};
  keep.fill(options.keep_classes.empty());
  for (std::uint8_t c : options.keep_classes) keep[c] = true;
  for (std::uint8_t c : options.drop_classes) keep[c] = false;
  // Formats 0-5 keep the class in the low 5 bits of byte 15 (the high bits are flags); 6-10
  // give it the whole of byte 16.
  const bool legacy = h.point_format <= 5;
  last = std::min(last, h.point_count);
  if (first >= last) return;
  const std::uint8_t* rec = file_data + h.point_data_offset + first * h.record_length;
  if (allFinite(h))
    decode<false>(rec, last - first, h, legacy ? 15 : 16, legacy ? 0x1F : 0xFF, keep, dropped_by_class, sink);
  else
    decode<true>(rec, last - first, h, legacy ? 15 : 16, legacy ? 0x1F : 0xFF, keep, dropped_by_class, sink);
}

}  // namespace las_detail

}  // namespace torrt
