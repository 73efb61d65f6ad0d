// The LAS public header block, VLR and EVLR headers: layout (ASPRS LAS 1.4 R15, tables 3-5 and
// 13-14 for earlier versions' subsets) and validation, before anything is allocated.
#include "las_detail.hpp"

#include <cmath>
#include <sstream>

namespace torrt {

std::size_t lasPointFormatSize(int point_format) {
  static const std::size_t kSize[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return point_format >= 0 && point_format <= 10 ? kSize[point_format] : 0;
}

namespace las_detail {
namespace {

constexpr std::size_t kVlrHeaderBytes = 54;
constexpr std::size_t kEvlrHeaderBytes = 60;
constexpr std::uint16_t kLaszipRecordId = 22204;

/// Public header bytes each minor version defines (1.0-1.2: 227, 1.3: 235, 1.4: 375).
std::size_t headerBytes(int minor) { return minor <= 2 ? 227 : minor == 3 ? 235 : 375; }

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void failLaz(const std::string& path, const std::string& why) {
  fail(path, "is LAZ-compressed (" + why +
                 "), which torrt does not read: decompress it first, e.g. `laszip -i in.laz -o out.las` "
                 "or `pdal translate in.laz out.las`");
}

void checkScaleOffset(const std::string& path, const LasHeader& h) {
  static const char* kAxis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(h.scale[a]) || h.scale[a] == 0)
      fail(path, std::string("LAS header: ") + kAxis[a] + " scale factor " + num(h.scale[a]) +
                     " (must be finite and non-zero)");
    if (!std::isfinite(h.offset[a]))
      fail(path, std::string("LAS header: ") + kAxis[a] + " offset " + num(h.offset[a]) + " (must be finite)");
  }
}

/// The records (VLRs, or EVLRs with extended) from byte `begin` to byte `end` of the file: each a
/// header (54 bytes, or 60 with a 64-bit length) and its payload. `limit` names `end` in messages.
void readRecords(const std::string& path, const std::uint8_t* data, std::uint64_t begin, std::uint64_t end,
                 std::uint32_t count, bool extended, const std::string& limit, LasInfo& info) {
  const char* kind = extended ? "EVLR" : "VLR";
  const std::uint64_t header_bytes = extended ? kEvlrHeaderBytes : kVlrHeaderBytes;
  if (static_cast<std::uint64_t>(count) * header_bytes > end - begin)
    fail(path, "LAS header: " + std::to_string(count) + " " + kind + "s need at least " +
                   std::to_string(static_cast<std::uint64_t>(count) * header_bytes) + " bytes, but only " +
                   std::to_string(end - begin) + " lie between byte " + std::to_string(begin) + " and " + limit);
  std::uint64_t pos = begin;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (pos + header_bytes > end)
      fail(path, std::string(kind) + " " + std::to_string(i) + ": header at byte " + std::to_string(pos) +
                     " runs past " + limit);
    const std::uint8_t* p = data + pos;
    LasVlr v;
    v.user_id = fixedString(p + 2, 16);
    v.record_id = u16(p + 18);
    v.data_length = extended ? u64(p + 20) : u16(p + 20);
    v.data_offset = pos + header_bytes;
    v.extended = extended;
    if (v.data_length > end - v.data_offset)
      fail(path, std::string(kind) + " " + std::to_string(i) + " (" + v.user_id + " " + std::to_string(v.record_id) +
                     "): record length " + std::to_string(v.data_length) + " runs past " + limit);
    pos = v.data_offset + v.data_length;
    info.vlrs.push_back(std::move(v));
  }
}

/// The EVLRs (1.4): from the start of the first EVLR, after the point data, to the end of the file.
void readEvlrs(const std::string& path, const std::uint8_t* data, std::size_t size, LasInfo& info) {
  const LasHeader& h = info.header;
  if (h.evlr_count == 0) return;
  const std::uint64_t points_end = h.point_data_offset + h.point_count * h.record_length;
  if (h.evlr_offset < points_end || h.evlr_offset > size)
    fail(path, "LAS header: start of first EVLR " + std::to_string(h.evlr_offset) +
                   " is outside the bytes after the point data [" + std::to_string(points_end) + ", " +
                   std::to_string(size) + "]");
  readRecords(path, data, h.evlr_offset, size, h.evlr_count, true,
              "the end of the file (" + std::to_string(size) + " bytes)", info);
}

/// The number of point records: the 64-bit count of 1.4 (the legacy count where it is 0), else
/// the legacy 32-bit count. A 1.4 file whose two non-zero counts disagree is rejected.
std::uint64_t pointCount(const std::string& path, const std::uint8_t* data, int minor) {
  const std::uint64_t legacy = u32(data + 107);
  if (minor < 4) return legacy;
  const std::uint64_t extended = u64(data + 247);
  if (extended == 0) return legacy;
  if (legacy != 0 && legacy != extended)
    fail(path, "LAS header: legacy number of point records " + std::to_string(legacy) +
                   " disagrees with the number of point records " + std::to_string(extended));
  return extended;
}

}  // namespace

LasInfo parseLasStructure(const std::string& path, const std::uint8_t* data, std::size_t size) {
  if (size < 4 || std::memcmp(data, "LASF", 4) != 0) fail(path, "not a LAS file: file signature is not 'LASF'");
  if (size < headerBytes(0))
    fail(path, "file is " + std::to_string(size) + " bytes, shorter than a LAS public header (227 bytes)");
  LasInfo info;
  LasHeader& h = info.header;
  h.version_major = data[24];
  h.version_minor = data[25];
  if (h.version_major != 1 || h.version_minor > 4)
    fail(path, "LAS header: unknown version " + std::to_string(h.version_major) + "." +
                   std::to_string(h.version_minor) + " (torrt reads 1.0-1.4)");
  h.header_size = u16(data + 94);
  const std::size_t need = headerBytes(h.version_minor);
  if (h.header_size < need)
    fail(path, "LAS header: header size " + std::to_string(h.header_size) + " is below the " + std::to_string(need) +
                   " bytes of LAS 1." + std::to_string(h.version_minor));
  if (h.header_size > size)
    fail(path, "LAS header: header size " + std::to_string(h.header_size) + " exceeds the file size (" +
                   std::to_string(size) + " bytes)");
  h.global_encoding = h.version_minor >= 2 ? u16(data + 6) : 0;
  h.system_identifier = fixedString(data + 26, 32);
  h.generating_software = fixedString(data + 58, 32);
  h.point_data_offset = u32(data + 96);
  h.vlr_count = u32(data + 100);
  const int raw_format = data[104];
  h.record_length = u16(data + 105);
  if (raw_format & 0xC0)
    failLaz(path, "point data format byte " + std::to_string(raw_format) + " has a compression bit set");
  h.point_format = raw_format;
  if (h.point_format > 10)
    fail(path, "LAS header: unknown point data format " + std::to_string(h.point_format) + " (torrt reads 0-10)");
  const std::size_t base = lasPointFormatSize(h.point_format);
  if (h.record_length < base)
    fail(path, "LAS header: point data record length " + std::to_string(h.record_length) + " is below the " +
                   std::to_string(base) + " bytes of point format " + std::to_string(h.point_format));
  for (int a = 0; a < 3; ++a) {
    h.scale[a] = f64(data + 131 + 8 * a);
    h.offset[a] = f64(data + 155 + 8 * a);
    h.bounds.max_m[a] = f64(data + 179 + 16 * a);
    h.bounds.min_m[a] = f64(data + 187 + 16 * a);
  }
  checkScaleOffset(path, h);
  if (h.point_data_offset < h.header_size || h.point_data_offset > size)
    fail(path, "LAS header: offset to point data " + std::to_string(h.point_data_offset) + " is outside [" +
                   std::to_string(h.header_size) + ", " + std::to_string(size) + "] (header size, file size)");
  readRecords(path, data, h.header_size, h.point_data_offset, h.vlr_count, false,
              "the point data offset " + std::to_string(h.point_data_offset), info);
  for (const LasVlr& v : info.vlrs)
    if (v.user_id == "laszip encoded" && v.record_id == kLaszipRecordId) failLaz(path, "it has a LASzip VLR 22204");
  h.point_count = pointCount(path, data, h.version_minor);
  const std::uint64_t room = (size - h.point_data_offset) / h.record_length;
  if (h.point_count > room)
    fail(path, "LAS header: number of point records " + std::to_string(h.point_count) + " needs " +
                   std::to_string(h.point_count) + " x " + std::to_string(h.record_length) + " bytes from offset " +
                   std::to_string(h.point_data_offset) + ", but the file holds only " + std::to_string(room) +
                   " records (" + std::to_string(size) + " bytes)");
  if (h.version_minor >= 4) {
    h.evlr_offset = u64(data + 235);
    h.evlr_count = u32(data + 243);
    readEvlrs(path, data, size, info);
  }
  info.format = "las-1." + std::to_string(h.version_minor) + "-pdrf" + std::to_string(h.point_format);
  return info;
}

}  // namespace las_detail
}  // namespace torrt
