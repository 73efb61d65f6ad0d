// The text formats without a header: XYZ / TXT / CSV point lists and Warframe .3dmap voxel maps.
#include "map_format.hpp"

#include <cctype>
#include <charconv>
#include <limits>
#include <sstream>
#include <string>

namespace torrt::map_format {
namespace {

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

/// A line written with decimal commas (a locale's "0,50;0,00;0,00", or "0,5 0,0 0,0") would be
/// read as other numbers, with the commas as separators: refused, with what it looks like. The
/// signs: ';' and ',' on one line; a whitespace-separated field with a comma between digits; a
/// comma-separated field with a leading zero ("0,05" -> "05"), which no number is written with.
std::string decimalCommaSign(const char* p, const char* end) {
  const std::string line(p, end);
  if (line.find(';') != std::string::npos && line.find(',') != std::string::npos)
    return "';' separates the columns and ',' marks the decimals";
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t fields_ws = 0;
  bool comma_between_digits = false;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    ++fields_ws;
    for (std::size_t k = b + 1; k + 1 < i; ++k)
      if (line[k] == ',' && digit(line[k - 1]) && digit(line[k + 1])) comma_between_digits = true;
  }
  if (fields_ws >= 2 && comma_between_digits) return "spaces separate the columns and ',' marks the decimals";
  std::size_t b = 0;
  while (b <= line.size()) {
    std::size_t e = line.find(',', b);
    if (e == std::string::npos) e = line.size();
    std::size_t q = b;
    while (q < e && std::isspace(static_cast<unsigned char>(line[q]))) ++q;
    if (q < e && (line[q] == '+' || line[q] == '-')) ++q;
    if (e != line.size() || b != 0)  // a comma-separated field
      if (q + 1 < e && line[q] == '0' && digit(line[q + 1]))
        return "a comma-separated field '" + line.substr(b, e - b) +
               "' has a leading zero, as the decimals of a decimal comma do";
    b = e + 1;
  }
  return "";
}

}  // namespace

RawCloud readXyz(const std::string& path, std::string_view data, PointSink& sink) {
  RawCloud out;
  out.format = "xyz";
  sink.begin(0, false);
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
    if (const std::string sign = decimalCommaSign(q, end); !sign.empty())
      fail(path, "line " + std::to_string(line_no) + ": '" + printable(std::string(q, end)) +
                     "' looks like decimal commas (" + sign + "): torrt reads '.' as the decimal mark and ',' ';' " +
                     "spaces as separators; convert the file (e.g. ',' -> '.' and ';' -> ' ')");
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
        fail(path,
             "line " + std::to_string(line_no) + ": non-numeric value '" + printable(std::string(cur, end)) + "'");
    }
    header_allowed = false;
    sink.add(v[0], v[1], v[2]);
  }
  return out;
}

RawCloud read3dmap(const std::string& path, std::string_view data, PointSink& sink) {
  RawCloud out;
  out.format = "3dmap";
  sink.begin(0, false);
  std::istringstream in{std::string(data)};
  std::string tag;
  long long nx = 0, ny = 0, nz = 0;
  if (!(in >> tag >> nx >> ny >> nz) || tag != "voxel") fail(path, "line 1: expected 'voxel X Y Z'");
  if (nx <= 0 || ny <= 0 || nz <= 0 || nx > 100000 || ny > 100000 || nz > 100000)
    fail(path,
         "line 1: bad voxel grid size " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz));
  long long x, y, z;
  std::size_t line = 1;
  while (in >> x) {
    ++line;
    if (!(in >> y >> z)) fail(path, "line " + std::to_string(line) + ": expected 3 integers");
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz)
      fail(path, "line " + std::to_string(line) + ": voxel (" + std::to_string(x) + "," + std::to_string(y) + "," +
                     std::to_string(z) + ") outside the grid");
    sink.add(double(x), double(y), double(z));
  }
  if (!in.eof()) fail(path, "line " + std::to_string(line + 1) + ": non-numeric value");
  out.declared_bounds = Aabb(Vec3::Zero(), Vec3(double(nx - 1), double(ny - 1), double(nz - 1)));
  return out;
}

}  // namespace torrt::map_format
