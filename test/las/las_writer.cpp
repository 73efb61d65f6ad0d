#include "las_writer.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace torrt::test {
namespace {

const std::size_t kBase[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

template <class T>
void append(std::string& b, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));  // the tests run on little-endian hosts
  b.append(raw, sizeof(T));
}
void appendFixed(std::string& b, const std::string& s, std::size_t n) {
  std::string f = s.substr(0, n);
  f.resize(n, '\0');
  b += f;
}

/// One point record: every field gets a value derived from the point, so misplaced reads show.
std::string record(const LasTestFile& f, const LasTestPoint& p, std::size_t i) {
  std::string r;
  append<std::int32_t>(r, p.x);
  append<std::int32_t>(r, p.y);
  append<std::int32_t>(r, p.z);
  append<std::uint16_t>(r, static_cast<std::uint16_t>(0xA000 + i));  // intensity
  if (f.format <= 5) {
    append<std::uint8_t>(r, 0x49);  // return 1 of 1, flags
    append<std::uint8_t>(r, static_cast<std::uint8_t>((p.flags & 0xE0) | (p.cls & 0x1F)));
    append<std::int8_t>(r, -17);                                       // scan angle rank
    append<std::uint8_t>(r, 0xEE);                                     // user data
    append<std::uint16_t>(r, 0xBEEF);                                  // point source id
    if (f.format == 1 || f.format >= 3) append<double>(r, 1.5e5 + i);  // GPS time
    if (f.format == 2 || f.format == 3 || f.format == 5)
      for (int c = 0; c < 3; ++c) append<std::uint16_t>(r, static_cast<std::uint16_t>(0x1111 * (c + 1)));
  } else {
    append<std::uint8_t>(r, 0x21);     // return 1 of 2
    append<std::uint8_t>(r, p.flags);  // flags, channel, edge
    append<std::uint8_t>(r, p.cls);
    append<std::uint8_t>(r, 0xEE);   // user data
    append<std::int16_t>(r, -3000);  // scan angle
    append<std::uint16_t>(r, 0xBEEF);
    append<double>(r, 2.5e8 + i);
    if (f.format == 7 || f.format == 8 || f.format == 10)
      for (int c = 0; c < 3; ++c) append<std::uint16_t>(r, static_cast<std::uint16_t>(0x1111 * (c + 1)));
    if (f.format == 8 || f.format == 10) append<std::uint16_t>(r, 0x4444);  // NIR
  }
  if (f.format == 4 || f.format == 5 || f.format == 9 || f.format == 10) {  // wave packet
    append<std::uint8_t>(r, 1);
    append<std::uint64_t>(r, 0x0102030405060708ull);
    append<std::uint32_t>(r, 256);
    append<float>(r, 12.5f);
    for (int c = 0; c < 3; ++c) append<float>(r, 0.25f * c);
  }
  if (r.size() != kBase[f.format]) throw std::logic_error("las_writer: wrong record size");
  r.append(f.extra_bytes, '\xAB');
  return r;
}

void appendVlr(std::string& b, const LasTestRecord& v, bool extended) {
  append<std::uint16_t>(b, 0);
  appendFixed(b, v.user_id, 16);
  append<std::uint16_t>(b, v.record_id);
  if (extended)
    append<std::uint64_t>(b, v.payload.size());
  else
    append<std::uint16_t>(b, static_cast<std::uint16_t>(v.payload.size()));
  appendFixed(b, "torrt test record", 32);
  b += v.payload;
}

}  // namespace

std::string lasBytes(const LasTestFile& f) {
  const std::size_t header = f.minor <= 2 ? 227 : f.minor == 3 ? 235 : 375;
  std::size_t vlr_bytes = 0;
  for (const auto& v : f.vlrs) vlr_bytes += 54 + v.payload.size();
  const std::size_t pad = f.minor == 0 ? 2 : 0;  // LAS 1.0: the 0xDDCC point data start signature
  const std::size_t offset = header + vlr_bytes + pad;
  const std::uint16_t rec_len = static_cast<std::uint16_t>(kBase[f.format] + f.extra_bytes);
  const std::uint64_t n = f.points.size();
  // LAS 1.4 leaves the legacy count 0 for formats 6-10; earlier versions have no other count.
  const bool legacy_ok = (f.format <= 5 || f.minor < 4) && n <= 0xFFFFFFFFull;

  std::string b = "LASF";
  append<std::uint16_t>(b, 7);  // file source id
  append<std::uint16_t>(b, f.global_encoding);
  append<std::uint32_t>(b, 0x12345678);  // GUID
  append<std::uint16_t>(b, 0x9abc);
  append<std::uint16_t>(b, 0xdef0);
  appendFixed(b, "GUIDGUID", 8);
  append<std::uint8_t>(b, 1);
  append<std::uint8_t>(b, static_cast<std::uint8_t>(f.minor));
  appendFixed(b, "torrt test", 32);
  appendFixed(b, "las_writer", 32);
  append<std::uint16_t>(b, 349);  // day of year
  append<std::uint16_t>(b, 2026);
  append<std::uint16_t>(b, static_cast<std::uint16_t>(header));
  append<std::uint32_t>(b, static_cast<std::uint32_t>(offset));
  append<std::uint32_t>(b, static_cast<std::uint32_t>(f.vlrs.size()));
  append<std::uint8_t>(b, static_cast<std::uint8_t>(f.format));
  append<std::uint16_t>(b, rec_len);
  append<std::uint32_t>(b, legacy_ok ? static_cast<std::uint32_t>(n) : 0);
  for (int r = 0; r < 5; ++r) append<std::uint32_t>(b, r == 0 && legacy_ok ? static_cast<std::uint32_t>(n) : 0);
  for (int a = 0; a < 3; ++a) append<double>(b, f.scale[a]);
  for (int a = 0; a < 3; ++a) append<double>(b, f.offset[a]);
  for (int a = 0; a < 3; ++a) {
    append<double>(b, 1e6 + a);   // max
    append<double>(b, -1e6 - a);  // min
  }
  if (f.minor >= 3) append<std::uint64_t>(b, 0);  // start of waveform data packet record
  if (f.minor >= 4) {
    append<std::uint64_t>(b, f.evlrs.empty() ? 0 : offset + n * rec_len);
    append<std::uint32_t>(b, static_cast<std::uint32_t>(f.evlrs.size()));
    append<std::uint64_t>(b, n);
    for (int r = 0; r < 15; ++r) append<std::uint64_t>(b, r == 0 ? n : 0);
  }
  if (b.size() != header) throw std::logic_error("las_writer: wrong header size");
  for (const auto& v : f.vlrs) appendVlr(b, v, false);
  if (pad) b += "\xDD\xCC";
  for (std::size_t i = 0; i < f.points.size(); ++i) b += record(f, f.points[i], i);
  for (const auto& v : f.evlrs) appendVlr(b, v, true);
  return b;
}

std::string writeBytes(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

void putU8(std::string& b, std::size_t at, std::uint8_t v) { b.at(at) = static_cast<char>(v); }
void putU16(std::string& b, std::size_t at, std::uint16_t v) { std::memcpy(&b.at(at + 1) - 1, &v, 2); }
void putU32(std::string& b, std::size_t at, std::uint32_t v) { std::memcpy(&b.at(at + 3) - 3, &v, 4); }
void putU64(std::string& b, std::size_t at, std::uint64_t v) { std::memcpy(&b.at(at + 7) - 7, &v, 8); }
void putF64(std::string& b, std::size_t at, double v) { std::memcpy(&b.at(at + 7) - 7, &v, 8); }

std::string geoKeyDirectory(const std::vector<std::array<std::uint16_t, 4>>& keys) {
  std::string b;
  for (std::uint16_t v :
       {std::uint16_t{1}, std::uint16_t{1}, std::uint16_t{0}, static_cast<std::uint16_t>(keys.size())})
    append<std::uint16_t>(b, v);
  for (const auto& k : keys)
    for (std::uint16_t v : k) append<std::uint16_t>(b, v);
  return b;
}

std::string geoDoubles(const std::vector<double>& values) {
  std::string b;
  for (double v : values) append<double>(b, v);
  return b;
}

std::vector<LasTestPoint> lasTestPoints(std::size_t n, int max_class, std::uint32_t seed) {
  std::vector<LasTestPoint> pts(n);
  std::uint64_t s = seed * 6364136223846793005ull + 1442695040888963407ull;
  auto next = [&s] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(s >> 32));
  };
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].x = next();
    pts[i].y = next();
    pts[i].z = next();
    pts[i].cls = static_cast<std::uint8_t>(i % static_cast<std::size_t>(max_class + 1));
    pts[i].flags = static_cast<std::uint8_t>(next() & 0xE0);
  }
  if (n >= 2) {
    pts[0].x = pts[0].y = pts[0].z = INT32_MIN;
    pts[1].x = pts[1].y = pts[1].z = INT32_MAX;
  }
  return pts;
}

}  // namespace torrt::test
