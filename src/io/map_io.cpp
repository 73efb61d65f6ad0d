#include "torrt/io/map_io.hpp"

#include "torrt/core/text.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace torrt {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string printable(const std::string& s) { return printableExcerpt(s, 40); }

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw IoError(path + ": " + what); }

void checkReadable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "is a directory, not a map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
}

std::uintmax_t fileSize(const std::string& path) {
  std::error_code ec;
  auto s = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read its size: " + ec.message());
  return s;
}

/// Reads header lines (up to `terminator` line, or the limit) as text. Returns the byte offset
/// of the body. Throws if no terminator within max_bytes.
struct Header {
  std::vector<std::string> lines;
  std::size_t body_offset = 0;
};

Header readHeader(const std::string& path, const std::string& data, bool (*is_last)(const std::string&),
                  const std::string& expected) {
  Header h;
  std::size_t pos = 0;
  const std::size_t limit = std::min<std::size_t>(data.size(), 1 << 20);
  while (pos < limit) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos || nl > limit) break;
    std::string line = data.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    h.lines.push_back(line);
    pos = nl + 1;
    if (is_last(line)) {
      h.body_offset = pos;
      return h;
    }
  }
  fail(path, "header: no '" + expected + "' line found (truncated or not this format)");
}

/// Only canonical headers reach PCL's own header parsers (fuzzing crashed them otherwise):
/// printable ASCII, and every keyword at most once.
void requireCanonical(const std::string& path, const Header& h, const std::vector<std::string>& once) {
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < h.lines.size(); ++i) {
    for (unsigned char c : h.lines[i])
      if (!(c == '\t' || (c >= 0x20 && c < 0x7f)))
        fail(path, "header line " + std::to_string(i + 1) + ": non-text byte " + std::to_string(static_cast<int>(c)));
    const auto sp = h.lines[i].find_first_of(" \t");
    const std::string key = h.lines[i].substr(0, sp);
    if (std::find(once.begin(), once.end(), key) == once.end()) continue;
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      fail(path, "header line " + std::to_string(i + 1) + ": keyword " + key + " repeated");
    seen.push_back(key);
  }
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  std::string t;
  while (ss >> t) w.push_back(t);
  return w;
}

bool parseCount(const std::string& s, unsigned long long& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::size_t countDataLines(const std::string& data, std::size_t from) {
  std::size_t n = 0;
  bool content = false;
  for (std::size_t i = from; i < data.size(); ++i) {
    const char c = data[i];
    if (c == '\n') {
      n += content;
      content = false;
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      content = true;
    }
  }
  return n + content;
}

/// Checks `rows` data lines from `pos` on: each must hold exactly `fields` numbers (nan/inf are
/// numbers here; they are dropped and counted later). Returns the position after the last row.
std::size_t checkAsciiRows(const std::string& path, const std::string& data, std::size_t pos, std::size_t first_line,
                           unsigned long long rows, std::size_t fields, const std::vector<std::string>& names) {
  std::size_t line_no = first_line;
  for (unsigned long long r = 0; r < rows && pos < data.size(); ++line_no) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + nl;
    pos = nl + 1;
    const char* q = p;
    while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    if (q == end) continue;  // blank lines are not rows
    std::size_t n = 0;
    while (q < end) {
      const char* tok = q;
      while (q < end && !std::isspace(static_cast<unsigned char>(*q))) ++q;
      double v;
      const char* b = tok;
      if (*b == '+') ++b;
      auto res = std::from_chars(b, q, v);
      const bool numeric = (res.ec == std::errc() || res.ec == std::errc::result_out_of_range) && res.ptr == q;
      if (!numeric)
        fail(path, "line " + std::to_string(line_no) + ": '" + printable(std::string(tok, q)) + "' is not a number (" +
                       (n < names.size() ? "field " + names[n] : "extra field") + ")");
      ++n;
      while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    }
    if (n != fields)
      fail(path, "line " + std::to_string(line_no) + ": " + std::to_string(n) + " values, header declares " +
                     std::to_string(fields));
    ++r;
  }
  return pos;
}

std::size_t lineOf(const std::string& data, std::size_t pos) {
  return static_cast<std::size_t>(std::count(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(pos), '\n')) + 1;
}

// ---------------------------------------------------------------- PLY
int plyTypeSize(const std::string& t) {
  static const std::pair<const char*, int> types[] = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},  {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [n, s] : types)
    if (t == n) return s;
  return 0;
}

void validatePly(const std::string& path, const std::string& data, std::string& format) {
  if (data.compare(0, 3, "ply") != 0) fail(path, "not a PLY file (first line is not 'ply')");
  Header h = readHeader(path, data, [](const std::string& l) { return l == "end_header"; }, "end_header");
  requireCanonical(path, h, {"format"});
  struct Element {
    std::string name;
    unsigned long long count = 0;
    long long row_bytes = 0;  // -1: has list properties (variable size)
    std::vector<std::string> props;
    std::vector<std::string> types;
  };
  std::vector<Element> elements;
  for (std::size_t i = 1; i + 1 < h.lines.size(); ++i) {
    const auto w = words(h.lines[i]);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2) fail(path, "header line " + std::to_string(i + 1) + ": format has no value");
      format = w[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, "header: format '" + printable(format) + "' is not ascii, binary_little_endian or binary_big_endian");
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
      } else {
        if (w.size() != 3 || !plyTypeSize(w[1]))
          fail(path, "header line " + std::to_string(i + 1) + ": bad property '" + printable(h.lines[i]) + "'");
        if (e.row_bytes >= 0) e.row_bytes += plyTypeSize(w[1]);
        e.props.push_back(w[2]);
        e.types.push_back(w[1]);
      }
    } else {
      fail(path, "header line " + std::to_string(i + 1) + ": unknown keyword '" + printable(w[0]) + "'");
    }
  }
  if (format.empty()) fail(path, "header: no format line");
  const Element* vertex = nullptr;
  for (const auto& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(path, "header: no 'element vertex'");
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find(vertex->props.begin(), vertex->props.end(), axis);
    if (it == vertex->props.end()) fail(path, std::string("header: element vertex has no property '") + axis + "'");
    // PCL's PointXYZ reader silently zeroes coordinates of any other type (found by fuzzing).
    const std::string& t = vertex->types[static_cast<std::size_t>(it - vertex->props.begin())];
    if (t != "float" && t != "float32")
      fail(path, std::string("header: property ") + axis + " is '" + printable(t) +
                     "': only float x, y, z are supported (convert, or use .xyz text)");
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
        checkAsciiRows(path, data, pos, lineOf(data, pos), e.count, e.props.size(), e.props);
        break;
      }
      for (unsigned long long r = 0; r < e.count && pos < data.size();) {
        std::size_t nl = data.find('\n', pos);
        if (nl == std::string::npos) nl = data.size();
        if (data.find_first_not_of(" \t\r", pos) < nl) ++r;
        pos = nl + 1;
      }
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
    if (vertex->row_bytes < 0) fail(path, "header: element vertex has a list property (unsupported)");
    if (need > body)
      fail(path, "truncated: header declares " + std::to_string(vertex->count) + " vertices (" + std::to_string(need) +
                     " bytes of data) but only " + std::to_string(body) + " bytes follow the header");
  }
}

// ---------------------------------------------------------------- PCD
/// Where the float32 x, y, z of each point sit in a validated binary PCD body.
struct PcdLayout {
  std::size_t body = 0;
  unsigned long long points = 0, point_bytes = 0, axis[3] = {0, 0, 0};
};

void validatePcd(const std::string& path, const std::string& data, std::string& format, PcdLayout& layout) {
  Header h = readHeader(path, data, [](const std::string& l) { return l.rfind("DATA", 0) == 0; }, "DATA");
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
        fail(path, "header line " + std::to_string(i + 1) + ": " + key + " has a bad value '" + printable(h.lines[i]) + "'");
    };
    if (key == "FIELDS") fields.assign(w.begin() + 1, w.end());
    else if (key == "SIZE") sizes.assign(w.begin() + 1, w.end());
    else if (key == "COUNT") counts.assign(w.begin() + 1, w.end());
    else if (key == "TYPE") types.assign(w.begin() + 1, w.end());
    else if (key == "VIEWPOINT") {
      double v;
      bool ok = w.size() == 8;
      for (std::size_t k = 1; ok && k < w.size(); ++k) {
        auto r = std::from_chars(w[k].data(), w[k].data() + w[k].size(), v);
        ok = r.ec == std::errc() && r.ptr == w[k].data() + w[k].size();
      }
      if (!ok) fail(path, "header line " + std::to_string(i + 1) + ": VIEWPOINT needs 7 numbers");
    }
    else if (key == "WIDTH") { num(width); have_width = true; }
    else if (key == "HEIGHT") num(height);
    else if (key == "POINTS") { num(points); have_points = true; }
    else if (key == "DATA") {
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
  if (sizes.size() != fields.size()) fail(path, "header: SIZE has " + std::to_string(sizes.size()) +
                                                    " entries for " + std::to_string(fields.size()) + " FIELDS");
  if (types.size() != fields.size())
    fail(path, "header: TYPE has " + std::to_string(types.size()) + " entries for " + std::to_string(fields.size()) + " FIELDS");
  unsigned long long point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    // SIZE must fit TYPE, and x, y, z must be float32: PCL reads past the field otherwise
    // (heap overflow found by fuzzing) or silently zeroes other types.
    const bool is_axis = fields[i] == "x" || fields[i] == "y" || fields[i] == "z";
    const bool ok_type = (types[i] == "F" && (sizes[i] == "4" || sizes[i] == "8")) ||
                         ((types[i] == "I" || types[i] == "U") &&
                          (sizes[i] == "1" || sizes[i] == "2" || sizes[i] == "4" || sizes[i] == "8"));
    if (!ok_type)
      fail(path, "header: field '" + printable(fields[i]) + "' has TYPE '" + printable(types[i]) + "' with SIZE '" +
                     printable(sizes[i]) + "'");
    if (is_axis && (types[i] != "F" || sizes[i] != "4" || (i < counts.size() && counts[i] != "1")))
      fail(path, "header: field " + fields[i] + " is TYPE " + printable(types[i]) + " SIZE " + printable(sizes[i]) +
                     ": only float32 x, y, z are supported (convert, or use .xyz text)");
    unsigned long long s = 0, c = 1;
    if (!parseCount(sizes[i], s) || (s != 1 && s != 2 && s != 4 && s != 8))
      fail(path, "header: SIZE of field '" + printable(fields[i]) + "' is '" + printable(sizes[i]) + "'");
    if (i < counts.size() && (!parseCount(counts[i], c) || c == 0 || c > 100000))
      fail(path, "header: COUNT of field '" + printable(fields[i]) + "' is '" + printable(counts[i]) + "'");
    if (is_axis) layout.axis[fields[i][0] - 'x'] = point_bytes;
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
                     std::to_string(points * point_bytes) + " bytes) but only " + std::to_string(body) + " bytes follow");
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
      fail(path, "header claims " + std::to_string(points) + " points but the body has only " + std::to_string(body) + " bytes");
    const std::size_t have = countDataLines(data, h.body_offset);
    if (have < points)
      fail(path, "truncated: header declares " + std::to_string(points) + " points, body has " + std::to_string(have) + " rows");
    std::size_t values = 0;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      unsigned long long c = 1;
      if (i < counts.size()) parseCount(counts[i], c);
      values += c;
      for (unsigned long long k = 0; k < c; ++k) names.push_back(fields[i]);
    }
    checkAsciiRows(path, data, h.body_offset, lineOf(data, h.body_offset), points, values, names);
  }
}

// ---------------------------------------------------------------- text formats
bool parseDouble(const char*& p, const char* end, double& v) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == ';')) ++p;
  if (p >= end) return false;
  const char* start = p;
  if (*p == '+') ++p;  // from_chars does not accept a leading '+'
  auto r = std::from_chars(p, end, v);
  if (r.ec == std::errc::result_out_of_range) {
    v = std::numeric_limits<double>::infinity();  // counted as non-finite
    p = r.ptr;
    return true;
  }
  if (r.ec != std::errc()) {
    p = start;
    return false;
  }
  p = r.ptr;
  return true;
}

RawCloud readXyz(const std::string& path, const std::string& data) {
  RawCloud out;
  out.format = "xyz";
  std::size_t pos = 0, line_no = 0;
  bool header_allowed = true;
  while (pos < data.size()) {
    std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + nl;
    if (end > p && end[-1] == '\r') --end;
    pos = nl + 1;
    ++line_no;
    const char* q = p;
    while (q < end && std::isspace(static_cast<unsigned char>(*q))) ++q;
    if (q == end || *q == '#' || *q == '/') continue;
    double v[3];
    const char* cur = q;
    int got = 0;
    while (got < 3 && parseDouble(cur, end, v[got])) ++got;
    if (got < 3) {
      // One header line (column names) is allowed before the first point.
      if (header_allowed && got == 0 && std::isalpha(static_cast<unsigned char>(*q))) {
        header_allowed = false;
        continue;
      }
      std::string text(q, end);
      fail(path, "line " + std::to_string(line_no) + ": expected 3 numbers x y z, got '" + printable(text) + "'");
    }
    // The rest of the line may hold more numeric columns (intensity, colour): they must be numbers.
    while (cur < end && (*cur == ' ' || *cur == '\t' || *cur == ',' || *cur == ';')) ++cur;
    if (cur < end) {
      double extra;
      const char* c2 = cur;
      if (!parseDouble(c2, end, extra))
        fail(path, "line " + std::to_string(line_no) + ": non-numeric value '" + printable(std::string(cur, end)) + "'");
    }
    header_allowed = false;
    Vec3 pt(v[0], v[1], v[2]);
    if (pt.allFinite()) out.points.push_back(pt);
    else ++out.non_finite_dropped;
  }
  return out;
}

RawCloud read3dmap(const std::string& path, const std::string& data) {
  RawCloud out;
  out.format = "3dmap";
  std::istringstream in(data);
  std::string tag;
  long long nx = 0, ny = 0, nz = 0;
  if (!(in >> tag >> nx >> ny >> nz) || tag != "voxel")
    fail(path, "line 1: expected 'voxel X Y Z'");
  if (nx <= 0 || ny <= 0 || nz <= 0 || nx > 100000 || ny > 100000 || nz > 100000)
    fail(path, "line 1: bad voxel grid size " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz));
  long long x, y, z;
  std::size_t line = 1;
  while (in >> x) {
    ++line;
    if (!(in >> y >> z)) fail(path, "line " + std::to_string(line) + ": expected 3 integers");
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz)
      fail(path, "line " + std::to_string(line) + ": voxel (" + std::to_string(x) + "," + std::to_string(y) + "," +
                     std::to_string(z) + ") outside the grid");
    out.points.emplace_back(double(x), double(y), double(z));
  }
  if (!in.eof()) fail(path, "line " + std::to_string(line + 1) + ": non-numeric value");
  return out;
}

template <typename Cloud>
RawCloud fromPcl(const Cloud& cloud, std::string format) {
  RawCloud out;
  out.format = std::move(format);
  out.points.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    Vec3 v(p.x, p.y, p.z);
    if (v.allFinite()) out.points.push_back(v);
    else ++out.non_finite_dropped;
  }
  return out;
}

struct QuietPcl {  // PCL prints its own errors to stderr: we report ours instead.
  pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(old); }
};

}  // namespace

RawCloud readPointCloudFile(const std::string& path) {
  checkReadable(path);
  const std::string ext = lower(fs::path(path).extension().string());
  const std::uintmax_t size = fileSize(path);
  if (size == 0) fail(path, "empty file");
  if (ext == ".ply" || ext == ".pcd") {
    const std::string data = readTextFile(path, "map");
    std::string format;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    QuietPcl quiet;
    if (ext == ".ply") {
      validatePly(path, data, format);
      pcl::PLYReader reader;
      if (reader.read(path, cloud) < 0) fail(path, "PCL could not parse the PLY body (corrupted or non-numeric data)");
    } else {
      PcdLayout layout;
      validatePcd(path, data, format, layout);
      if (format == "binary") {
        // Read here from the validated layout: PCL's reader crashed (SEGV, found by fuzzing) on
        // a binary body holding newline bytes after a well-formed header.
        RawCloud out;
        out.format = "pcd-binary";
        out.points.reserve(static_cast<std::size_t>(layout.points));
        for (unsigned long long k = 0; k < layout.points; ++k) {
          const char* rec = data.data() + layout.body + k * layout.point_bytes;
          float v[3];
          for (int a = 0; a < 3; ++a) std::memcpy(&v[a], rec + layout.axis[a], sizeof(float));
          const Vec3 q(v[0], v[1], v[2]);
          if (q.allFinite()) out.points.push_back(q);
          else ++out.non_finite_dropped;
        }
        return out;
      }
      pcl::PCDReader reader;
      if (reader.read(path, cloud) < 0) fail(path, "PCL could not parse the PCD body (corrupted or non-numeric data)");
    }
    return fromPcl(cloud, ext.substr(1) + "-" + format);
  }
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return readXyz(path, readTextFile(path, "map"));
  if (ext == ".3dmap") return read3dmap(path, readTextFile(path, "map"));
  fail(path, "unknown extension '" + printable(ext) + "' (expected .ply, .pcd, .xyz, .txt, .csv or .3dmap)");
}

MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning) {
  RawCloud raw = readPointCloudFile(path);
  if (raw.points.empty())
    throw MapError(path + ": no usable points (" + std::to_string(raw.non_finite_dropped) + " non-finite dropped)");
  return PointCloudMap::fromPoints(std::move(raw.points), cleaning, path, raw.non_finite_dropped);
}

namespace {
void putFloat(std::string& out, float f) {
  char b[4];
  std::memcpy(b, &f, 4);  // the library targets little-endian hosts (x86_64, aarch64)
  out.append(b, 4);
}
}  // namespace

std::string scenePly(const PointCloudMap& map, const std::vector<ColoredPath>& paths, double path_spacing_m) {
  std::vector<std::pair<Vec3, const ColoredPath*>> path_pts;
  for (const auto& cp : paths) {
    for (std::size_t i = 0; i + 1 < cp.points.size(); ++i) {
      const double len = (cp.points[i + 1] - cp.points[i]).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / path_spacing_m)));
      for (int k = 0; k < n; ++k) path_pts.emplace_back(cp.points[i] + (cp.points[i + 1] - cp.points[i]) * (double(k) / n), &cp);
    }
    if (!cp.points.empty()) path_pts.emplace_back(cp.points.back(), &cp);
  }
  const Vec3& off = map.offset();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment torrt scene: map grey, paths coloured\n";
  if (!off.isZero()) out += "comment offset_xyz " + formatVec(off) + " (added to the written coordinates)\n";
  out += "element vertex " + std::to_string(map.size() + path_pts.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nend_header\n";
  out.reserve(out.size() + 15 * (map.size() + path_pts.size()));
  for (const auto& p : map.points()) {
    const Vec3 q = p.cast<double>() + off;
    putFloat(out, float(q.x())); putFloat(out, float(q.y())); putFloat(out, float(q.z()));
    out.push_back(char(150)); out.push_back(char(150)); out.push_back(char(150));
  }
  for (const auto& [p, cp] : path_pts) {
    const Vec3 q = p + off;
    putFloat(out, float(q.x())); putFloat(out, float(q.y())); putFloat(out, float(q.z()));
    out.push_back(static_cast<char>(cp->r)); out.push_back(static_cast<char>(cp->g)); out.push_back(static_cast<char>(cp->b));
  }
  return out;
}

std::string xyzText(const std::vector<Vec3f>& points, const Vec3& offset) {
  std::string out;
  out.reserve(points.size() * 30);
  char buf[96];
  for (const auto& p : points) {
    std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f\n", p.x() + offset.x(), p.y() + offset.y(), p.z() + offset.z());
    out += buf;
  }
  return out;
}

std::string pointsPly(const std::vector<Vec3f>& points, const std::string& comment) {
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) out += "comment " + comment + "\n";
  out += "element vertex " + std::to_string(points.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  out.reserve(out.size() + 12 * points.size());
  for (const auto& p : points) {
    putFloat(out, p.x()); putFloat(out, p.y()); putFloat(out, p.z());
  }
  return out;
}

}  // namespace torrt
