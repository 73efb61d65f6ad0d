#include "map_format.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// PLY bodies are read here from the validated header, from the bytes already in memory (one read
// of the file, no PCL): float or double x, y, z are copied bit for bit (byte-swapped for
// big-endian), ASCII values are parsed as their declared type (float or double), correctly rounded;
// integer x, y, z (char ... uint32) are read as their integer value (scale 1, offset 0).
namespace torrt::map_format {
namespace {

/// The position after `rows` non-blank lines from `pos`.
std::size_t skipAsciiRows(std::string_view data, std::size_t pos, unsigned long long rows) {
  for (unsigned long long r = 0; r < rows && pos < data.size();) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    if (data.find_first_not_of(" \t\r", pos) < nl) ++r;
    pos = nl + 1;
  }
  return pos;
}

int plyTypeSize(const std::string& t) {
  static const std::pair<const char*, int> types[] = {{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
                                                      {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
                                                      {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
                                                      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [n, s] : types)
    if (t == n) return s;
  return 0;
}

struct Element {
  std::string name;
  unsigned long long count = 0;
  long long row_bytes = 0;  // -1: has list properties (variable size)
  std::vector<std::string> props;
  std::vector<std::string> types;  // "list" for a list property
  std::vector<int> bytes;          // scalar: its size; list: the size of one item
  std::vector<int> count_bytes;    // list: the size of its count; scalar: 0
};

/// What the reader needs of a validated header.
struct PlyLayout {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  std::vector<Element> elements;
  std::size_t vertex = 0;  // index into elements
  std::size_t body = 0;    // byte offset of the body
};

/// For an ASCII row of element `e`: the token index of each property (a list's index is its
/// count's), or the number of tokens the row needs (> tokens.size()) if it is short, or -1 for a
/// list count that is not a non-negative integer at token `bad`.
long long propertyColumns(const Element& e, const Tokens& tokens, std::vector<std::size_t>& column, std::size_t& bad) {
  column.assign(e.props.size(), 0);
  std::size_t t = 0;
  for (std::size_t k = 0; k < e.props.size(); ++k) {
    column[k] = t;
    if (e.count_bytes[k] == 0) {
      ++t;
      continue;
    }
    if (t >= tokens.size()) return static_cast<long long>(t + 1);
    unsigned long long n = 0;
    const auto r = std::from_chars(tokens[t].first, tokens[t].second, n);
    if (r.ec != std::errc() || r.ptr != tokens[t].second) {
      bad = t;
      return -1;
    }
    t += 1 + static_cast<std::size_t>(std::min<unsigned long long>(n, 1u << 30));
  }
  return static_cast<long long>(t);
}

std::string propertyList(const Element& e) {
  std::string s;
  for (std::size_t k = 0; k < e.props.size(); ++k)
    s += (k ? ", " : "") + (e.count_bytes[k] ? "list " : std::string()) + e.props[k];
  return s;
}

/// ASCII vertex rows with list properties: every row must hold exactly what its properties and
/// list counts say, and numbers only.
void checkAsciiListRows(const std::string& path, std::string_view data, std::size_t pos, const Element& e) {
  Tokens tokens;
  std::vector<std::size_t> column;
  std::size_t line_no = lineOf(data, pos);
  for (unsigned long long r = 0; r < e.count && pos < data.size(); ++line_no) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    tokenize(data.data() + pos, data.data() + nl, tokens);
    pos = nl + 1;
    if (tokens.empty()) continue;
    ++r;
    std::size_t bad = 0;
    const long long need = propertyColumns(e, tokens, column, bad);
    if (need < 0)
      fail(path, "line " + std::to_string(line_no) + ": list count '" +
                     printable(std::string(tokens[bad].first, tokens[bad].second)) + "' is not a non-negative integer");
    if (static_cast<std::size_t>(need) != tokens.size())
      fail(path, "line " + std::to_string(line_no) + ": " + std::to_string(tokens.size()) + " values, but the vertex " +
                     "properties (" + propertyList(e) + ") with this row's list counts need " + std::to_string(need));
    for (const auto& [b0, q] : tokens) {
      double v;
      const char* b = b0;
      if (*b == '+') ++b;
      const auto res = std::from_chars(b, q, v);
      if (!((res.ec == std::errc() || res.ec == std::errc::result_out_of_range) && res.ptr == q))
        fail(path, "line " + std::to_string(line_no) + ": '" + printable(std::string(b0, q)) + "' is not a number");
    }
  }
}

PlyLayout validatePly(const std::string& path, std::string_view data) {
  if (data.compare(0, 3, "ply") != 0) fail(path, "not a PLY file (first line is not 'ply')");
  Header h = readHeader(
      path, data, [](const std::string& l) { return l == "end_header"; }, "end_header");
  requireCanonical(path, h, {"format"});
  PlyLayout layout;
  layout.body = h.body_offset;
  std::string& format = layout.format;
  std::vector<Element>& elements = layout.elements;
  for (std::size_t i = 1; i + 1 < h.lines.size(); ++i) {
    const auto w = words(h.lines[i]);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2) fail(path, "header line " + std::to_string(i + 1) + ": format has no value");
      format = w[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path,
             "header: format '" + printable(format) + "' is not ascii, binary_little_endian or binary_big_endian");
    } else if (w[0] == "element") {
      Element e;
      if (w.size() != 3 || !parseCount(w[2], e.count))
        fail(path, "header line " + std::to_string(i + 1) + ": bad element line '" + printable(h.lines[i]) + "'");
      e.name = w[1];
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) fail(path, "header line " + std::to_string(i + 1) + ": property before any element");
      Element& e = elements.back();
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5 || !plyTypeSize(w[2]) || !plyTypeSize(w[3]))
          fail(path, "header line " + std::to_string(i + 1) + ": bad list property '" + printable(h.lines[i]) + "'");
        e.row_bytes = -1;
        e.props.push_back(w[4]);
        e.types.push_back("list");
        e.bytes.push_back(plyTypeSize(w[3]));
        e.count_bytes.push_back(plyTypeSize(w[2]));
      } else {
        if (w.size() != 3 || !plyTypeSize(w[1]))
          fail(path, "header line " + std::to_string(i + 1) + ": bad property '" + printable(h.lines[i]) + "'");
        if (e.row_bytes >= 0) e.row_bytes += plyTypeSize(w[1]);
        e.props.push_back(w[2]);
        e.types.push_back(w[1]);
        e.bytes.push_back(plyTypeSize(w[1]));
        e.count_bytes.push_back(0);
      }
    } else {
      fail(path, "header line " + std::to_string(i + 1) + ": unknown keyword '" + printable(w[0]) + "'");
    }
  }
  if (format.empty()) fail(path, "header: no format line");
  const Element* vertex = nullptr;
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == "vertex") {
      vertex = &elements[i];
      layout.vertex = i;
    }
  if (!vertex) fail(path, "header: no 'element vertex'");
  if (vertex->row_bytes < 0 && format != "ascii")
    fail(path,
         "header: binary element vertex has a list property (read in ASCII PLY only: convert the file, or drop "
         "the list)");
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(vertex->props.begin(), vertex->props.end(), axis);
    if (it == vertex->props.end()) fail(path, std::string("header: element vertex has no property '") + axis + "'");
  }
  if (vertex->count == 0) fail(path, "header: element vertex count is 0 (no points)");
  const std::size_t body = data.size() - h.body_offset;
  if (format == "ascii") {
    // Each vertex row needs at least one byte per property plus separators.
    if (vertex->count > body / 2 + 1)
      fail(path, "header claims " + std::to_string(vertex->count) + " vertices but the body has only " +
                     std::to_string(body) + " bytes (truncated?)");
    std::size_t need = 0;
    for (const auto& e : elements) need += e.count;
    const std::size_t have = countDataLines(data, h.body_offset);
    if (have < need)
      fail(path, "truncated: header declares " + std::to_string(need) + " data rows, body has " + std::to_string(have));
    // Vertex rows must be numbers (PCL would read garbage as 0). Rows of earlier elements are
    // skipped by count.
    std::size_t pos = h.body_offset;
    for (const auto& e : elements) {
      if (&e == vertex) {
        if (e.row_bytes >= 0)
          checkAsciiRows(path, data, pos, lineOf(data, pos), e.count, e.props.size(), e.props);
        else
          checkAsciiListRows(path, data, pos, e);
        break;
      }
      pos = skipAsciiRows(data, pos, e.count);
    }
  } else {
    // Binary: fixed-size elements up to the first variable one must fit.
    unsigned long long need = 0;
    for (const auto& e : elements) {
      if (e.row_bytes < 0) break;
      if (e.count > (1ULL << 40) / static_cast<unsigned long long>(std::max<long long>(1, e.row_bytes)))
        fail(path, "header: element " + e.name + " count " + std::to_string(e.count) + " is absurd");
      need += e.count * static_cast<unsigned long long>(e.row_bytes);
    }
    if (need > body)
      fail(path, "truncated: header declares " + std::to_string(vertex->count) + " vertices (" + std::to_string(need) +
                     " bytes of data) but only " + std::to_string(body) + " bytes follow the header");
  }
  return layout;
}

/// Unsigned value of `bytes` bytes in the file's byte order.
std::uint64_t readUnsigned(const char* p, int bytes, bool big_endian) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) {
    const auto b = static_cast<unsigned char>(p[big_endian ? i : bytes - 1 - i]);
    v = (v << 8) | b;
  }
  return v;
}

float readFloat(const char* p, bool big_endian) {
  char b[4];
  std::memcpy(b, p, 4);
  if (big_endian) {
    std::swap(b[0], b[3]);
    std::swap(b[1], b[2]);
  }
  float f;
  std::memcpy(&f, b, 4);  // the library targets little-endian hosts (x86_64, aarch64)
  return f;
}

double readDouble(const char* p, bool big_endian) {
  char b[8];
  std::memcpy(b, p, 8);
  if (big_endian) std::reverse(b, b + 8);
  double d;
  std::memcpy(&d, b, 8);
  return d;
}

bool isFloatType(const std::string& t) { return t == "float" || t == "float32" || t == "double" || t == "float64"; }
bool isSignedType(const std::string& t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}

/// A coordinate of PLY type `type` (size `bytes`): float, double, or an integer taken at its value.
double readCoordinate(const char* p, const std::string& type, int bytes, bool big_endian) {
  if (isFloatType(type)) return bytes == 8 ? readDouble(p, big_endian) : static_cast<double>(readFloat(p, big_endian));
  const std::uint64_t u = readUnsigned(p, bytes, big_endian);
  if (!isSignedType(type)) return static_cast<double>(u);
  const int shift = 64 - 8 * bytes;  // sign-extend from `bytes` bytes
  return static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
}

/// The range of a PLY integer type.
void integerRange(const std::string& type, int bytes, double& lo, double& hi) {
  const double span = std::ldexp(1.0, 8 * bytes);
  lo = isSignedType(type) ? -span / 2 : 0.0;
  hi = isSignedType(type) ? span / 2 - 1 : span - 1;
}

/// A validated ASCII number as float: correctly rounded; out of range gives +-inf or a
/// subnormal / 0, as strtof does.
float parseFloat(const char* b, const char* e) {
  if (b < e && *b == '+') ++b;
  float v = 0.0f;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc::result_out_of_range) return std::strtof(std::string(b, e).c_str(), nullptr);
  return v;
}

/// The same as double (strtod on overflow).
double parseDouble(const char* b, const char* e) {
  if (b < e && *b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc::result_out_of_range) return std::strtod(std::string(b, e).c_str(), nullptr);
  return v;
}

/// The vertex property that holds the ASPRS class of each point: `classification` as PDAL writes it
/// or `scalar_Classification` as CloudCompare does (a scalar field), in any case. Not `class` or
/// `label`: those name semantic-segmentation labels, whose codes are no ASPRS classes (the default
/// drop of 7 and 18 would delete real points of theirs).
struct ClassColumn {
  bool present = false;
  std::size_t prop = 0;    ///< index among the vertex properties
  std::size_t offset = 0;  ///< binary: byte offset in the record
  std::string name, type;
  int bytes = 0;
};

ClassColumn findClassColumn(const Element& v) {
  ClassColumn c;
  for (std::size_t k = 0, at = 0; k < v.props.size(); ++k) {
    const std::string n = lowerAscii(v.props[k]);
    if (v.count_bytes[k] == 0 && (n == "classification" || n == "scalar_classification")) {
      c.present = true;
      c.prop = k;
      c.offset = at;
      c.name = v.props[k];
      c.type = v.types[k];
      c.bytes = v.bytes[k];
      return c;
    }
    if (v.row_bytes >= 0) at += static_cast<std::size_t>(v.bytes[k]);
  }
  return c;
}

/// A classification value as a class code; anything but an integer 0-255 is an error naming the
/// vertex (1-based), the property and the value as the file gives it.
std::uint8_t classCode(const std::string& path, double value, const std::string& text, unsigned long long vertex,
                       const ClassColumn& c) {
  if (!(value >= 0.0 && value <= 255.0 && value == std::floor(value)))
    fail(path, "vertex " + std::to_string(vertex) + ": " + c.name + " '" + printable(text) +
                   "' is not a class code 0-255 (property " + c.type + " " + c.name + ")");
  return static_cast<std::uint8_t>(value);
}

/// The class of a binary record's vertex `vertex` (1-based).
std::uint8_t binaryClass(const std::string& path, const char* rec, const ClassColumn& c, bool big,
                         unsigned long long vertex) {
  if (c.bytes == 1 && !isSignedType(c.type)) return static_cast<std::uint8_t>(rec[c.offset]);  // uchar, uint8
  const double v = readCoordinate(rec + c.offset, c.type, c.bytes, big);
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return classCode(path, v, text, vertex, c);
}

void readBinaryVertices(const std::string& path, std::string_view data, const PlyLayout& layout, PointSink& out,
                        ClassFilter* classes) {
  const bool big = layout.format == "binary_big_endian";
  std::size_t pos = layout.body;
  auto need = [&](std::uint64_t bytes) {
    if (bytes > data.size() - pos)
      fail(path, "truncated: the body ends inside element data (" + std::to_string(data.size() - layout.body) +
                     " bytes follow the header)");
  };
  for (std::size_t i = 0; i < layout.vertex; ++i) {  // skip the elements before the vertices
    const Element& e = layout.elements[i];
    if (e.row_bytes >= 0) {
      need(e.count * static_cast<std::uint64_t>(e.row_bytes));
      pos += static_cast<std::size_t>(e.count * static_cast<std::uint64_t>(e.row_bytes));
      continue;
    }
    for (unsigned long long r = 0; r < e.count; ++r)
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        std::uint64_t bytes = static_cast<std::uint64_t>(e.bytes[k]);
        if (e.count_bytes[k] > 0) {
          need(static_cast<std::uint64_t>(e.count_bytes[k]));
          const std::uint64_t n = readUnsigned(data.data() + pos, e.count_bytes[k], big);
          pos += static_cast<std::size_t>(e.count_bytes[k]);
          if (n > (data.size() - pos) / bytes + 1) need(data.size());  // cannot fit: truncated
          bytes *= n;
        }
        need(bytes);
        pos += static_cast<std::size_t>(bytes);
      }
  }
  const Element& v = layout.elements[layout.vertex];
  std::size_t offset[3] = {0, 0, 0};
  int size[3] = {4, 4, 4};
  std::string type[3] = {"float", "float", "float"};
  for (std::size_t k = 0, at = 0; k < v.props.size(); at += static_cast<std::size_t>(v.bytes[k]), ++k)
    if (v.props[k] == "x" || v.props[k] == "y" || v.props[k] == "z") {
      offset[v.props[k][0] - 'x'] = at;
      size[v.props[k][0] - 'x'] = v.bytes[k];
      type[v.props[k][0] - 'x'] = v.types[k];
    }
  const auto row = static_cast<std::size_t>(v.row_bytes);
  need(v.count * static_cast<std::uint64_t>(row));
  out.begin(static_cast<std::size_t>(v.count), true);
  const bool plain_float = !big && size[0] == 4 && size[1] == 4 && size[2] == 4 && isFloatType(type[0]) &&
                           isFloatType(type[1]) && isFloatType(type[2]);
  const ClassColumn cls = findClassColumn(v);
  if (classes && cls.present) {  // the class of each record first: a dropped one is not decoded
    decodeRecords(static_cast<std::size_t>(v.count), out, [&](std::size_t lo, std::size_t hi, PointSink& sink) {
      const int part = &sink == &out ? 0 : 1;  // the first part, or the fork's
      auto& kept = classes->kept[static_cast<std::size_t>(part)];
      auto& dropped = classes->dropped[static_cast<std::size_t>(part)];
      constexpr std::size_t kBlock = 1024;
      double block[3 * kBlock];
      std::size_t m = 0;
      for (std::size_t k = lo; k < hi; ++k) {
        const char* rec = data.data() + pos + k * row;
        const std::uint8_t c = binaryClass(path, rec, cls, big, k + 1);
        if (!classes->keep[c]) {
          ++dropped[c];
          continue;
        }
        double* xyz = block + 3 * m;
        for (int a = 0; a < 3; ++a) {
          if (plain_float) {
            float f;
            std::memcpy(&f, rec + offset[a], 4);
            xyz[a] = f;
          } else {
            xyz[a] = readCoordinate(rec + offset[a], type[a], size[a], big);
          }
        }
        if (std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2])) ++kept[c];
        if (++m == kBlock) {
          sink.addBlock(block, m);
          m = 0;
        }
      }
      if (m > 0) sink.addBlock(block, m);
    });
    return;
  }
  if (plain_float) {  // the common layout: no per-value type dispatch, blocks of points
    decodeRecords(static_cast<std::size_t>(v.count), out, [&](std::size_t lo, std::size_t hi, PointSink& sink) {
      addInBlocks(lo, hi, sink, [&](std::size_t k, double* xyz) {
        const char* rec = data.data() + pos + k * row;
        for (int a = 0; a < 3; ++a) {
          float c;
          std::memcpy(&c, rec + offset[a], 4);
          xyz[a] = c;
        }
      });
    });
    return;
  }
  for (unsigned long long k = 0; k < v.count; ++k) {
    const char* rec = data.data() + pos + k * row;
    out.add(readCoordinate(rec + offset[0], type[0], size[0], big),
            readCoordinate(rec + offset[1], type[1], size[1], big),
            readCoordinate(rec + offset[2], type[2], size[2], big));
  }
}

void readAsciiVertices(const std::string& path, std::string_view data, const PlyLayout& layout, PointSink& out,
                       ClassFilter* classes) {
  std::size_t pos = layout.body;
  for (std::size_t i = 0; i < layout.vertex; ++i) pos = skipAsciiRows(data, pos, layout.elements[i].count);
  const Element& v = layout.elements[layout.vertex];
  std::size_t prop[3] = {0, 0, 0};
  bool wide[3] = {false, false, false};
  bool integer[3] = {false, false, false};
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (std::size_t k = 0; k < v.props.size(); ++k)
    if (v.props[k] == "x" || v.props[k] == "y" || v.props[k] == "z") {
      const int a = v.props[k][0] - 'x';
      prop[a] = k;
      wide[a] = v.bytes[k] == 8;
      integer[a] = !isFloatType(v.types[k]);
      if (integer[a]) integerRange(v.types[k], v.bytes[k], lo[a], hi[a]);
    }
  const ClassColumn cls = findClassColumn(v);
  const bool filter = classes && cls.present;
  out.begin(static_cast<std::size_t>(v.count), false);
  Tokens tokens;
  std::vector<std::size_t> column;
  for (unsigned long long r = 0; r < v.count && pos < data.size();) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    tokenize(data.data() + pos, data.data() + nl, tokens);
    pos = nl + 1;
    if (tokens.empty()) continue;  // blank lines are not rows
    ++r;
    std::size_t bad = 0;
    propertyColumns(v, tokens, column, bad);  // validated: the counts fit
    double c[3];
    for (int a = 0; a < 3; ++a) {
      const auto& [tb, te] = tokens[column[prop[a]]];
      if (integer[a]) {
        c[a] = parseDouble(tb, te);
        if (!(c[a] == std::floor(c[a]) && c[a] >= lo[a] && c[a] <= hi[a]))
          fail(path, "vertex " + std::to_string(r) + ": " + std::string(1, static_cast<char>('x' + a)) + " '" +
                         printable(std::string(tb, te)) + "' is not an integer of its type (" +
                         std::to_string(static_cast<long long>(lo[a])) + " to " +
                         std::to_string(static_cast<long long>(hi[a])) + ")");
      } else {
        c[a] = wide[a] ? parseDouble(tb, te) : static_cast<double>(parseFloat(tb, te));
      }
    }
    if (filter) {  // after the coordinates: a dropped row is checked all the same
      const auto& [cb, ce] = tokens[column[cls.prop]];
      const std::uint8_t point_class = classCode(path, parseDouble(cb, ce), std::string(cb, ce), r, cls);
      if (!classes->keep[point_class]) {
        ++classes->dropped[0][point_class];
        continue;
      }
      if (std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])) ++classes->kept[0][point_class];
    }
    out.add(c[0], c[1], c[2]);
  }
}

}  // namespace

RawCloud readPly(const std::string& path, std::string_view data, PointSink& sink, ClassFilter* classes) {
  const PlyLayout layout = validatePly(path, data);
  RawCloud out;
  out.format = "ply-" + layout.format;
  const Element& v = layout.elements[layout.vertex];
  for (std::size_t k = 0; k < v.props.size(); ++k)
    if ((v.props[k] == "x" || v.props[k] == "y" || v.props[k] == "z") && v.bytes[k] == 4 && isFloatType(v.types[k]))
      out.float32_coordinates = true;
  if (classes) {
    const ClassColumn cls = findClassColumn(v);
    classes->found = cls.present;
    classes->property = cls.present ? cls.type + " " + cls.name : "vertex properties: " + propertyList(v);
  }
  if (layout.format == "ascii")
    readAsciiVertices(path, data, layout, sink, classes);
  else
    readBinaryVertices(path, data, layout, sink, classes);
  return out;
}

}  // namespace torrt::map_format
