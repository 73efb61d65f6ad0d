#include "map_format.hpp"

#include "torrt/core/error.hpp"

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <charconv>
#include <cstring>

namespace torrt::map_format {
namespace {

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

template <typename Cloud>
RawCloud fromPcl(const Cloud& cloud, std::string format) {
  RawCloud out;
  out.format = std::move(format);
  out.float32_coordinates = true;  // only float32 x, y, z are accepted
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

RawCloud readPcd(const std::string& path, const std::string& data) {
  std::string format;
  PcdLayout layout;
  validatePcd(path, data, format, layout);
  if (format == "binary") {
    // Read here from the validated layout: PCL's reader crashed (SEGV, found by fuzzing) on
    // a binary body holding newline bytes after a well-formed header.
    RawCloud out;
    out.format = "pcd-binary";
    out.float32_coordinates = true;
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
  pcl::PointCloud<pcl::PointXYZ> cloud;
  QuietPcl quiet;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) < 0) fail(path, "PCL could not parse the PCD body (corrupted or non-numeric data)");
  return fromPcl(cloud, "pcd-" + format);
}

}  // namespace torrt::map_format
