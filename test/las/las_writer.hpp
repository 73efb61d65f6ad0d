#pragma once
// A small LAS writer for the tests, written from the ASPRS LAS 1.4 R15 tables independently of the
// reader: it fills every field of the header and of each record, so a reader that takes a field
// from the wrong offset reads a wrong value.
#include "torrt/core/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace torrt::test {

struct LasTestPoint {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint8_t cls = 0;    ///< the class (formats 0-5: 0-31)
  std::uint8_t flags = 0;  ///< formats 0-5: the high 3 bits of the classification byte; 6-10: byte 15
};

struct LasTestRecord {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::string payload;
};

struct LasTestFile {
  int minor = 2;                  ///< LAS 1.minor
  int format = 0;                 ///< point data record format
  std::uint16_t extra_bytes = 0;  ///< bytes after the format's fields in each record
  std::uint16_t global_encoding = 0;
  Vec3 scale{0.01, 0.001, 0.25};
  Vec3 offset{1000.5, -2000.25, 10};
  std::vector<LasTestPoint> points;
  std::vector<LasTestRecord> vlrs;
  std::vector<LasTestRecord> evlrs;  ///< 1.4 only
};

/// The bytes of the file.
std::string lasBytes(const LasTestFile& f);
/// Writes bytes to dir/name and returns the path.
std::string writeBytes(const std::string& dir, const std::string& name, const std::string& bytes);

/// Little-endian patches of a byte string (the hostile-header tests).
void putU8(std::string& b, std::size_t at, std::uint8_t v);
void putU16(std::string& b, std::size_t at, std::uint16_t v);
void putU32(std::string& b, std::size_t at, std::uint32_t v);
void putU64(std::string& b, std::size_t at, std::uint64_t v);
void putF64(std::string& b, std::size_t at, double v);

/// A GeoKeyDirectory payload (VLR LASF_Projection 34735): entries {key, location, count, value}.
std::string geoKeyDirectory(const std::vector<std::array<std::uint16_t, 4>>& keys);
/// Payload of doubles (VLR 34736).
std::string geoDoubles(const std::vector<double>& values);

/// `n` points with coordinates from a fixed-seed generator (extremes of int32 included) and the
/// classes cycling through 0..max_class.
std::vector<LasTestPoint> lasTestPoints(std::size_t n, int max_class, std::uint32_t seed);

}  // namespace torrt::test
