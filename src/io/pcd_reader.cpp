#include "map_format.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <charconv>
#include <cstring>

namespace torrt::map_format {
namespace {

/// Where x, y, z of each point sit in a validated PCD body, and their TYPE and SIZE.
struct PcdLayout {
  std::size_t body = 0;
  unsigned long long points = 0, point_bytes = 0, axis[3] = {0, 0, 0};
  std::size_t column[3] = {0, 0, 0};  ///< ascii: the value index of each axis in a row
  char type[3] = {'F', 'F', 'F'};     ///< F, I or U
  int size[3] = {4, 4, 4};
  unsigned long long field_bytes[3] = {4, 4, 4};  ///< SIZE x COUNT of each axis' field
  /// True if an axis is float32: the file rounds coordinates to float32 (RawCloud::coordinate_step_m).
  bool float32() const {
    for (int a = 0; a < 3; ++a)
      if (type[a] == 'F' && size[a] == 4) return true;
    return false;
  }
};

void validatePcd(const std::string& path, std::string_view data, std::string& format, PcdLayout& layout) {
  Header h = readHeader(
      path, data, [](const std::string& l) { return l.rfind("DATA", 0) == 0; }, "DATA");
  requireCanonical(path, h, {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS"});
  std::vector<std::string> fields, sizes, counts, types;
  unsigned long long width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  for (std::size_t i = 0; i < h.lines.size(); ++i) {
    const auto w = words(h.lines[i]);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    auto num = [&](unsigned long long& v) {
      if (w.size() != 2 || !parseCount(w[1], v))
        fail(path,
             "header line " + std::to_string(i + 1) + ": " + key + " has a bad value '" + printable(h.lines[i]) + "'");
    };
    if (key == "FIELDS")
      fields.assign(w.begin() + 1, w.end());
    else if (key == "SIZE")
      sizes.assign(w.begin() + 1, w.end());
    else if (key == "COUNT")
      counts.assign(w.begin() + 1, w.end());
    else if (key == "TYPE")
      types.assign(w.begin() + 1, w.end());
    else if (key == "VIEWPOINT") {
      double v;
      bool ok = w.size() == 8;
      for (std::size_t k = 1; ok && k < w.size(); ++k) {
        auto r = std::from_chars(w[k].data(), w[k].data() + w[k].size(), v);
        ok = r.ec == std::errc() && r.ptr == w[k].data() + w[k].size();
      }
      if (!ok) fail(path, "header line " + std::to_string(i + 1) + ": VIEWPOINT needs 7 numbers");
    } else if (key == "WIDTH") {
      num(width);
      have_width = true;
    } else if (key == "HEIGHT")
      num(height);
    else if (key == "POINTS") {
      num(points);
      have_points = true;
    } else if (key == "DATA") {
      if (w.size() != 2) fail(path, "header: DATA line has no type");
      format = w[1];
      if (format != "ascii" && format != "binary" && format != "binary_compressed")
        fail(path, "header: DATA '" + printable(format) + "' is not ascii, binary or binary_compressed");
    } else if (key != "VERSION") {
      fail(path, "header line " + std::to_string(i + 1) + ": unknown keyword '" + printable(key) + "'");
    }
  }
  for (const char* axis : {"x", "y", "z"})
    if (std::find(fields.begin(), fields.end(), axis) == fields.end())
      fail(path, std::string("header: FIELDS has no '") + axis + "'");
  if (!have_width) fail(path, "header: no WIDTH");
  if (!have_points) points = width * height;
  if (points == 0) fail(path, "header: POINTS is 0 (no points)");
  if (height != 0 && width > 0 && points != width * height)
    fail(path, "header: POINTS " + std::to_string(points) + " != WIDTH*HEIGHT " + std::to_string(width * height));
  if (sizes.size() != fields.size())
    fail(path, "header: SIZE has " + std::to_string(sizes.size()) + " entries for " + std::to_string(fields.size()) +
                   " FIELDS");
  if (types.size() != fields.size())
    fail(path, "header: TYPE has " + std::to_string(types.size()) + " entries for " + std::to_string(fields.size()) +
                   " FIELDS");
  unsigned long long point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    // SIZE must fit TYPE: PCL reads past the field otherwise (heap overflow found by fuzzing).
    const bool is_axis = fields[i] == "x" || fields[i] == "y" || fields[i] == "z";
    const bool ok_type = (types[i] == "F" && (sizes[i] == "4" || sizes[i] == "8")) ||
                         ((types[i] == "I" || types[i] == "U") &&
                          (sizes[i] == "1" || sizes[i] == "2" || sizes[i] == "4" || sizes[i] == "8"));
    if (!ok_type)
      fail(path, "header: field '" + printable(fields[i]) + "' has TYPE '" + printable(types[i]) + "' with SIZE '" +
                     printable(sizes[i]) + "'");
    if (is_axis && i < counts.size() && counts[i] != "1")
      fail(path, "header: field " + fields[i] + " has COUNT " + printable(counts[i]) + ": x, y, z must have COUNT 1");
    unsigned long long s = 0, c = 1;
    if (!parseCount(sizes[i], s) || (s != 1 && s != 2 && s != 4 && s != 8))
      fail(path, "header: SIZE of field '" + printable(fields[i]) + "' is '" + printable(sizes[i]) + "'");
    if (i < counts.size() && (!parseCount(counts[i], c) || c == 0 || c > 100000))
      fail(path, "header: COUNT of field '" + printable(fields[i]) + "' is '" + printable(counts[i]) + "'");
    if (is_axis) {
      const int a = fields[i][0] - 'x';
      layout.axis[a] = point_bytes;
      layout.type[a] = types[i][0];
      layout.size[a] = static_cast<int>(s);
      layout.field_bytes[a] = s * c;
    }
    point_bytes += s * c;
  }
  const std::size_t body = data.size() - h.body_offset;
  layout.body = h.body_offset;
  layout.points = points;
  layout.point_bytes = point_bytes;
  if (points > (1ULL << 40) / std::max<unsigned long long>(1, point_bytes))
    fail(path, "header: POINTS " + std::to_string(points) + " is absurd");
  if (format == "binary") {
    if (points * point_bytes > body)
      fail(path, "truncated: header declares " + std::to_string(points) + " points (" +
                     std::to_string(points * point_bytes) + " bytes) but only " + std::to_string(body) +
                     " bytes follow");
  } else if (format == "binary_compressed") {
    if (body < 8) fail(path, "truncated: binary_compressed body has no size fields");
    std::uint32_t sizes2[2];
    std::memcpy(sizes2, data.data() + h.body_offset, 8);
    if (sizes2[0] > body - 8)
      fail(path, "truncated: compressed size " + std::to_string(sizes2[0]) + " > " + std::to_string(body - 8) +
                     " bytes available");
    if (sizes2[1] != points * point_bytes)
      fail(path, "header/body mismatch: uncompressed size " + std::to_string(sizes2[1]) + " != POINTS*point size " +
                     std::to_string(points * point_bytes));
  } else {
    if (points > body / 2 + 1)
      fail(path, "header claims " + std::to_string(points) + " points but the body has only " + std::to_string(body) +
                     " bytes");
    const std::size_t have = countDataLines(data, h.body_offset);
    if (have < points)
      fail(path, "truncated: header declares " + std::to_string(points) + " points, body has " + std::to_string(have) +
                     " rows");
    std::size_t values = 0;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      unsigned long long c = 1;
      if (i < counts.size()) parseCount(counts[i], c);
      if (fields[i] == "x" || fields[i] == "y" || fields[i] == "z") layout.column[fields[i][0] - 'x'] = values;
      values += c;
      for (unsigned long long k = 0; k < c; ++k) names.push_back(fields[i]);
    }
    checkAsciiRows(path, data, h.body_offset, lineOf(data, h.body_offset), points, values, names);
  }
}

/// A binary value of TYPE F, I or U and SIZE `size` (little-endian, as PCL writes on every host
/// torrt targets).
double binaryValue(const char* p, char type, int size) {
  if (type == 'F') {
    if (size == 8) {
      double d;
      std::memcpy(&d, p, 8);
      return d;
    }
    float f;
    std::memcpy(&f, p, 4);
    return static_cast<double>(f);
  }
  std::uint64_t u = 0;
  for (int i = size - 1; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(p[i]);
  if (type == 'U') return static_cast<double>(u);
  const int shift = 64 - 8 * size;
  return static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
}

/// An ascii body, from the rows validateAscii checked: each axis parsed as a double; an I / U
/// axis must hold an integer within its SIZE.
RawCloud readAsciiBody(const std::string& path, std::string_view data, const PcdLayout& layout, PointSink& sink) {
  RawCloud out;
  out.format = "pcd-ascii";
  out.float32_coordinates = layout.float32();
  sink.begin(static_cast<std::size_t>(layout.points), false);
  std::size_t pos = layout.body;
  Tokens tokens;
  for (unsigned long long r = 0; r < layout.points && pos < data.size();) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    const char* q = data.data() + pos;
    const char* end = data.data() + nl;
    pos = nl + 1;
    tokenize(q, end, tokens);
    if (tokens.empty()) continue;
    ++r;
    double c[3];
    for (int a = 0; a < 3; ++a) {
      const auto& [tb0, te] = tokens[layout.column[a]];
      const char* tb = tb0 < te && *tb0 == '+' ? tb0 + 1 : tb0;
      double v = 0;
      if (layout.type[a] == 'F' && layout.size[a] == 4) {  // a float32 field: the float the text rounds to
        float f = 0;
        const auto res = std::from_chars(tb, te, f);
        if (res.ec == std::errc::result_out_of_range) f = std::strtof(std::string(tb, te).c_str(), nullptr);
        v = static_cast<double>(f);
      } else {
        const auto res = std::from_chars(tb, te, v);
        if (res.ec == std::errc::result_out_of_range) v = std::strtod(std::string(tb, te).c_str(), nullptr);
      }
      if (layout.type[a] != 'F') {
        const double span = std::ldexp(1.0, 8 * layout.size[a]);
        const double lo = layout.type[a] == 'I' ? -span / 2 : 0.0, hi = layout.type[a] == 'I' ? span / 2 - 1 : span - 1;
        if (!(v == std::floor(v) && v >= lo && v <= hi))
          fail(path, "point " + std::to_string(r) + ": " + std::string(1, static_cast<char>('x' + a)) + " '" +
                         printable(std::string(tb0, te)) + "' is not an integer of TYPE " + layout.type[a] + " SIZE " +
                         std::to_string(layout.size[a]));
      }
      c[a] = v;
    }
    sink.add(c[0], c[1], c[2]);
  }
  return out;
}

/// LZF (liblzf's format, which PCL's binary_compressed bodies use) of `in` into exactly `out_size`
/// bytes. Every literal run and back reference is checked against both buffers: a corrupted body
/// is an error naming the file, never a read or write outside them.
std::vector<char> lzfDecompress(const std::string& path, const unsigned char* in, std::size_t in_size,
                                std::size_t out_size) {
  // Nothing is allocated for a size the data cannot hold: three LZF bytes give at most 264.
  if (out_size > 88 * in_size + 32)
    fail(path, "corrupted binary_compressed body: " + std::to_string(in_size) + " compressed bytes cannot hold the " +
                   std::to_string(out_size) + " bytes of POINTS x point size");
  std::vector<char> out(out_size);
  std::size_t ip = 0, op = 0;
  const auto corrupt = [&](const char* what) {
    fail(path, std::string("corrupted binary_compressed body: ") + what + " at compressed byte " + std::to_string(ip));
  };
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (len > in_size - ip) corrupt("a literal run passes the end of the data");
      if (len > out_size - op) corrupt("a literal run passes the uncompressed size");
      std::memcpy(out.data() + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;  // a back reference: length - 2 in 3 bits (7: one more length byte)
    if (len == 7) {
      if (ip >= in_size) corrupt("a back reference is cut off");
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) corrupt("a back reference is cut off");
    const std::size_t back = ((ctrl & 0x1Fu) << 8) + in[ip++] + 1;
    if (back > op) corrupt("a back reference points before the start");
    if (len > out_size - op) corrupt("a back reference passes the uncompressed size");
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap itself
  }
  if (op != out_size) corrupt("the data ends before the uncompressed size");
  return out;
}

/// A binary_compressed body: LZF of the fields one after another (all points' x, then all y, ...),
/// each axis read from its block.
RawCloud readCompressedBody(const std::string& path, std::string_view data, const PcdLayout& layout, PointSink& sink) {
  std::uint32_t sizes[2];
  std::memcpy(sizes, data.data() + layout.body, 8);  // validated: the sizes are there and agree
  const std::vector<char> raw =
      lzfDecompress(path, reinterpret_cast<const unsigned char*>(data.data() + layout.body + 8), sizes[0], sizes[1]);
  RawCloud out;
  out.format = "pcd-binary_compressed";
  out.float32_coordinates = layout.float32();
  sink.begin(static_cast<std::size_t>(layout.points), false);
  for (unsigned long long k = 0; k < layout.points; ++k) {
    double v[3];
    for (int a = 0; a < 3; ++a)
      v[a] = binaryValue(raw.data() + layout.points * layout.axis[a] + k * layout.field_bytes[a], layout.type[a],
                         layout.size[a]);
    sink.add(v[0], v[1], v[2]);
  }
  return out;
}

}  // namespace

RawCloud readPcd(const std::string& path, std::string_view data, PointSink& sink) {
  std::string format;
  PcdLayout layout;
  validatePcd(path, data, format, layout);
  if (format == "binary") {
    // Decoded from the validated layout (the body holds every record the header declares),
    // in blocks, on two threads for a large body.
    RawCloud out;
    out.format = "pcd-binary";
    out.float32_coordinates = layout.float32();
    sink.begin(static_cast<std::size_t>(layout.points), true);
    decodeRecords(static_cast<std::size_t>(layout.points), sink, [&](std::size_t lo, std::size_t hi, PointSink& part) {
      addInBlocks(lo, hi, part, [&](std::size_t k, double* xyz) {
        const char* rec = data.data() + layout.body + k * layout.point_bytes;
        for (int a = 0; a < 3; ++a) xyz[a] = binaryValue(rec + layout.axis[a], layout.type[a], layout.size[a]);
      });
    });
    return out;
  }
  if (format == "ascii") return readAsciiBody(path, data, layout, sink);
  return readCompressedBody(path, data, layout, sink);
}

}  // namespace torrt::map_format
