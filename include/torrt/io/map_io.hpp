#pragma once
// Map files. Formats, chosen by extension (case-insensitive):
//   .ply  ASCII / binary little- and big-endian, float or double x, y, z (read by torrt from the bytes
//         it validated: the file is read once)
//   .pcd  ascii / binary / binary_compressed, float32 x, y, z (binary read by torrt, the others
//         through PCL)
//   .xyz .txt .csv  plain text, one point a line, "x y z" or "x,y,z" (extra columns ignored;
//                   '#' comments and one non-numeric header line allowed)
//   .3dmap  Warframe voxel maps (Brewer & Sturtevant 2018): blocked voxel centres
//   .las    LAS 1.0-1.4, point formats 0-10 (io/las.hpp): scaled to metres by the file's units
//           (GeoKeys or WKT), noise classes 7 and 18 dropped; LAZ is refused with how to decompress
// Headers are validated before anything is allocated: a header that claims more points than the
// file can hold is rejected, so memory stays bounded by the real size of the file.
// Every failure throws IoError with a one-line message naming the file, the field and the value.
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <string>
#include <vector>

namespace torrt {

struct RawCloud {
  std::vector<Vec3> points;          ///< finite points, file frame, in metres (file units x the unit factors)
  std::size_t non_finite_dropped = 0;
  std::string format;                ///< "ply-binary_little_endian", "pcd-binary_compressed", "las-1.2-pdrf3", ...
  std::string crs;                   ///< "EPSG:N", the file's WKT, or "" where the file states none
  double unit_to_m = 1.0;            ///< metres per horizontal file unit, applied to x and y
  double vertical_unit_to_m = 1.0;   ///< metres per vertical file unit, applied to z
  std::string units_note;            ///< where the unit factors come from ("" for formats without metadata)
  std::size_t class_dropped = 0;     ///< LAS: points dropped by their classification
  std::string classes_note;          ///< LAS: which classes were dropped and kept
};

/// Reads the points of a map file. Throws IoError.
RawCloud readPointCloudFile(const std::string& path);

/// Reads and cleans a map file: readPointCloudFile + PointCloudMap::fromPoints. If `file_info` is
/// given, it receives what the file said about itself (the RawCloud without its points: format,
/// CRS, unit factors, classes), for reports. Throws IoError (file problems) or MapError (no usable
/// points).
MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning = {}, RawCloud* file_info = nullptr);

/// Binary little-endian PLY with double x,y,z and uchar red,green,blue: the map in grey and each
/// path in its colour (densified every `path_spacing_m` so it shows as a line). Local frame
/// points are written in the map file's frame (+ map offset) as double, so UTM coordinates keep
/// their precision and viewers show the scene where the map is; a header comment says so.
struct ColoredPath {
  Path points;                       ///< local frame
  std::uint8_t r = 255, g = 0, b = 0;
};
std::string scenePly(const PointCloudMap& map, const std::vector<ColoredPath>& paths, double path_spacing_m = 0.1);

/// Writes an ASCII XYZ file of the points (file coordinates): used to export generated maps.
std::string xyzText(const std::vector<Vec3f>& points, const Vec3& offset = Vec3::Zero());
/// Binary little-endian PLY (float x, y, z) of the points, for exporting generated maps.
std::string pointsPly(const std::vector<Vec3f>& points, const std::string& comment = "");

}  // namespace torrt
