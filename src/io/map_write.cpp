// Map and scene files torrt writes: scene.ply, --export-map (PLY, XYZ, CSV), generated maps.
#include "torrt/io/map_io.hpp"

#include "map_format.hpp"
#include "torrt/core/error.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace torrt {

using map_format::printable;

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

std::string scenePly(const PointCloudMap& map, const std::vector<ColoredPath>& paths, double path_spacing_m,
                     std::size_t max_map_points) {
  return scenePly(map, decimateScene(map.points(), max_map_points), paths, path_spacing_m);
}

std::string scenePly(const PointCloudMap& map, const SceneCloud& cloud, const std::vector<ColoredPath>& paths,
                     double path_spacing_m) {
  std::vector<std::pair<Vec3, const ColoredPath*>> path_pts;
  for (const auto& cp : paths) {
    for (std::size_t i = 0; i + 1 < cp.points.size(); ++i) {
      const double len = (cp.points[i + 1] - cp.points[i]).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / path_spacing_m)));
      for (int k = 0; k < n; ++k)
        path_pts.emplace_back(cp.points[i] + (cp.points[i + 1] - cp.points[i]) * (double(k) / n), &cp);
    }
    if (!cp.points.empty()) path_pts.emplace_back(cp.points.back(), &cp);
  }
  const Vec3& off = map.offset();
  // A map without an offset has its file's coordinates as its float points: float keeps them
  // exactly (the paths to float precision), in 15 bytes a point instead of 27.
  const bool as_float = off.isZero();
  std::string out =
      std::string("ply\nformat binary_little_endian 1.0\ncomment torrt scene: map grey, paths coloured\n") +
      (as_float ? "comment x, y, z are float, in the map file's frame: nothing to add\n"
                : "comment x, y, z are double, in the map file's frame: nothing to add\n");
  const std::vector<Vec3f>& grey = cloud.points_m;
  if (grey.size() < cloud.total) {
    char note[160];
    std::snprintf(note, sizeof note, "comment map decimated: %zu of %zu points, the first of each %.3f m voxel\n",
                  grey.size(), cloud.total, cloud.spacing_m);
    out += note;
  }
  const char* type = as_float ? "float" : "double";
  out += "element vertex " + std::to_string(grey.size() + path_pts.size()) + "\nproperty " + type + " x\nproperty " +
         type + " y\nproperty " + type +
         " z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  // Records written in place into the sized string, not appended field by field.
  const std::size_t xyz = as_float ? 12 : 24, record = xyz + 3;
  std::size_t at = out.size();
  out.resize(at + record * (grey.size() + path_pts.size()));
  const auto put = [&](const auto& q, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    char* rec = &out[at];
    std::memcpy(rec, q.data(), xyz);  // the library targets little-endian hosts (x86_64, aarch64)
    rec[xyz] = static_cast<char>(r);
    rec[xyz + 1] = static_cast<char>(g);
    rec[xyz + 2] = static_cast<char>(b);
    at += record;
  };
  if (as_float) {
    for (const Vec3f& p : grey) put(p, 150, 150, 150);
    for (const auto& [p, cp] : path_pts) put(Vec3f(p.cast<float>()), cp->r, cp->g, cp->b);
  } else {
    for (const Vec3f& p : grey) put(Vec3(p.cast<double>() + off), 150, 150, 150);
    for (const auto& [p, cp] : path_pts) put(Vec3(p + off), cp->r, cp->g, cp->b);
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
    putFloat(out, p.x());
    putFloat(out, p.y());
    putFloat(out, p.z());
  }
  return out;
}

namespace {
std::string mapFileExtension(const std::string& file_name) {
  return map_format::lowerAscii(fs::path(file_name).extension().string());
}

/// The shortest text that reads back to exactly v.
void putShortest(std::string& out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void putShortest(std::string& out, float v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
}  // namespace

bool isMapFileTextName(const std::string& file_name) {
  const std::string ext = mapFileExtension(file_name);
  return ext == ".ply" || ext == ".xyz" || ext == ".txt" || ext == ".csv";
}

std::string mapFileText(const PointCloudMap& map, const std::string& file_name, const std::string& note) {
  const std::string ext = mapFileExtension(file_name);
  if (!isMapFileTextName(file_name))
    throw InvalidArgument("map file '" + printable(file_name) + "': extension '" + printable(ext) +
                          "' is not written (expected .ply, .xyz, .txt or .csv)");
  std::string single_line_note = note;
  for (char& c : single_line_note)
    if (c == '\n' || c == '\r') c = ' ';
  const Vec3& off = map.offset();
  // Without an offset the file frame is the local one: the floats are the coordinates.
  const bool wide = !off.isZero();
  std::string out;
  if (ext == ".ply") {
    out = "ply\nformat binary_little_endian 1.0\ncomment torrt map, file frame";
    if (!single_line_note.empty()) out += "; " + single_line_note;
    const char* type = wide ? "double" : "float";
    out += "\nelement vertex " + std::to_string(map.size()) + "\nproperty " + type + " x\nproperty " + type +
           " y\nproperty " + type + " z\nend_header\n";
    out.reserve(out.size() + (wide ? 24 : 12) * map.size());
    for (const auto& p : map.points()) {
      if (wide) {
        const Vec3 q = p.cast<double>() + off;  // exact: a float plus a round offset
        putDouble(out, q.x());
        putDouble(out, q.y());
        putDouble(out, q.z());
      } else {
        putFloat(out, p.x());
        putFloat(out, p.y());
        putFloat(out, p.z());
      }
    }
    return out;
  }
  const char sep = ext == ".csv" ? ',' : ' ';
  if (!single_line_note.empty()) out += "# torrt map, file frame; " + single_line_note + "\n";
  out.reserve(out.size() + 32 * map.size());
  for (const auto& p : map.points()) {
    for (int a = 0; a < 3; ++a) {
      if (a) out += sep;
      if (off[a] != 0.0)
        putShortest(out, double(p[a]) + off[a]);
      else
        putShortest(out, p[a]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace torrt
