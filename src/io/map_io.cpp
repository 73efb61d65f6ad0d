#include "torrt/io/map_io.hpp"

#include "torrt/io/las.hpp"

#include "map_format.hpp"

#include "torrt/core/text.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"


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

using map_format::fail;
using map_format::printable;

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

/// A LAS file as a RawCloud in metres: x, y scaled by the horizontal unit (not for geographic
/// coordinates, which are angles), z by the vertical one.
RawCloud readLasCloud(const std::string& path) {
  LasCloud las = readLas(path);
  RawCloud out;
  const LasCrs& crs = las.info.crs;
  out.format = las.info.format;
  out.crs = crs.epsg > 0 ? "EPSG:" + std::to_string(crs.epsg) : crs.wkt;
  out.unit_to_m = crs.geographic ? 1.0 : crs.horizontal_unit_to_m;
  out.vertical_unit_to_m = crs.vertical_unit_to_m;
  out.units_note = crs.units_note;
  out.non_finite_dropped = las.non_finite_dropped;
  std::string kept, dropped;
  for (int c = 0; c < 256; ++c) {
    const auto k = las.kept_by_class[static_cast<std::size_t>(c)], d = las.dropped_by_class[static_cast<std::size_t>(c)];
    if (k) kept += (kept.empty() ? "" : ", ") + std::to_string(c) + ": " + std::to_string(k);
    if (d) dropped += (dropped.empty() ? "" : ", ") + std::to_string(c) + ": " + std::to_string(d);
    out.class_dropped += d;
  }
  out.classes_note = "kept classes {" + kept + "}, dropped {" + dropped + "} (noise, 7 and 18, is dropped by default)";
  out.points = std::move(las.points);
  if (out.unit_to_m != 1.0 || out.vertical_unit_to_m != 1.0)
    for (Vec3& p : out.points) {
      p.x() *= out.unit_to_m;
      p.y() *= out.unit_to_m;
      p.z() *= out.vertical_unit_to_m;
    }
  return out;
}

}  // namespace

RawCloud readPointCloudFile(const std::string& path) {
  checkReadable(path);
  const std::string ext = lower(fs::path(path).extension().string());
  const std::uintmax_t size = fileSize(path);
  if (size == 0) fail(path, "empty file");
  if (ext == ".ply") return map_format::readPly(path, readTextFile(path, "map"));
  if (ext == ".pcd") return map_format::readPcd(path, readTextFile(path, "map"));
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return readXyz(path, readTextFile(path, "map"));
  if (ext == ".3dmap") return read3dmap(path, readTextFile(path, "map"));
  if (ext == ".las") return readLasCloud(path);
  if (ext == ".laz")
    fail(path, "LAZ (compressed LAS) is not read: decompress it first, e.g. `laszip -i " + printable(path) +
                   " -o out.las` or `pdal translate " + printable(path) + " out.las`");
  fail(path, "unknown extension '" + printable(ext) + "' (expected .ply, .pcd, .xyz, .txt, .csv, .3dmap or .las)");
}

MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning, RawCloud* file_info) {
  RawCloud raw = readPointCloudFile(path);
  if (file_info) {
    *file_info = raw;
    file_info->points.clear();
    file_info->points.shrink_to_fit();
  }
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
void putDouble(std::string& out, double d) {
  char b[8];
  std::memcpy(b, &d, 8);
  out.append(b, 8);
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
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment torrt scene: map grey, paths coloured\n"
                    "comment x, y, z are double, in the map file's frame: nothing to add\n";
  out += "element vertex " + std::to_string(map.size() + path_pts.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nend_header\n";
  out.reserve(out.size() + 27 * (map.size() + path_pts.size()));
  const auto put = [&out](const Vec3& q, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    for (int a = 0; a < 3; ++a) putDouble(out, q[a]);
    out.push_back(static_cast<char>(r));
    out.push_back(static_cast<char>(g));
    out.push_back(static_cast<char>(b));
  };
  for (const auto& p : map.points()) put(p.cast<double>() + off, 150, 150, 150);
  for (const auto& [p, cp] : path_pts) put(p + off, cp->r, cp->g, cp->b);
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
