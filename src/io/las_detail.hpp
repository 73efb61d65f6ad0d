#pragma once
// Internals of the LAS reader (include/torrt/io/las.hpp), shared by src/io/las_*.cpp and the tests.
#include "torrt/io/las.hpp"

#include "io/mapped_file.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

namespace torrt::las_detail {

/// Little-endian field readers; p must point at sizeof(T) readable bytes.
inline std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::int32_t i32(const std::uint8_t* p) { return static_cast<std::int32_t>(u32(p)); }
inline std::uint64_t u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(u32(p)) | (static_cast<std::uint64_t>(u32(p + 4)) << 32);
}
inline double f64(const std::uint8_t* p) {
  const std::uint64_t bits = u64(p);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

/// A fixed-size, NUL-padded character field as a string (up to the first NUL).
std::string fixedString(const std::uint8_t* p, std::size_t n);

/// Throws IoError("<path>: <what>").
[[noreturn]] void fail(const std::string& path, const std::string& what);

using io_detail::MappedFile;

/// Receives the points of the kept classes, in file units and frame; `finite` is false for a
/// point whose scaled coordinates overflow.
class LasPointSink {
 public:
  virtual ~LasPointSink() = default;
  virtual void add(const Vec3& p, std::uint8_t point_class, bool finite) = 0;
};

/// One pass over the records [first, last) of the point block of a validated file (header `h`,
/// from parseLasStructure; by default all of them): the points of the classes `options` keeps go
/// to `sink`, the others are counted by class.
void decodeLasPoints(const std::uint8_t* file_data, const LasHeader& h, const LasReadOptions& options,
                     std::array<std::uint64_t, 256>& dropped_by_class, LasPointSink& sink, std::uint64_t first = 0,
                     std::uint64_t last = std::numeric_limits<std::uint64_t>::max());

/// Validates the public header, the VLR and EVLR headers and the point block's extent of a LAS
/// file of `size` bytes at `data`; rejects LAZ. Fills everything but info.crs.
LasInfo parseLasStructure(const std::string& path, const std::uint8_t* data, std::size_t size);

/// The CRS and unit factors from the GeoKey and WKT records of `info`.
LasCrs parseLasCrs(const std::string& path, const std::uint8_t* data, const LasInfo& info);

/// What a WKT (OGC WKT1 or WKT2) text says about units and EPSG code.
struct WktUnits {
  int epsg = 0;
  bool geographic = false;
  double horizontal_unit_to_m = 0;  ///< 0: not stated
  double vertical_unit_to_m = 0;    ///< 0: not stated
};
/// Throws IoError naming `path` and the position when the text is not well-formed WKT.
WktUnits parseWktUnits(const std::string& path, const std::string& wkt);

}  // namespace torrt::las_detail
