#pragma once
// Map files. Formats, chosen by extension (case-insensitive):
//   .ply  ASCII / binary little- and big-endian, float or double x, y, z (read by torrt from the bytes
//         it validated: the file is read once)
//   .pcd  ascii / binary / binary_compressed, float32 x, y, z (binary read by torrt, the others
//         through PCL)
//   .xyz .txt .csv  plain text, one point a line, "x y z" or "x,y,z" (extra columns ignored;
//                   '#' comments and one non-numeric header line allowed; '.' is the decimal
//                   mark: a line with decimal commas is refused, never misread)
//   .3dmap  Warframe voxel maps (Brewer & Sturtevant 2018): blocked voxel centres
//   .las    LAS 1.0-1.4, point formats 0-10 (io/las.hpp): scaled to metres by the file's units
//           (GeoKeys or WKT), noise classes 7 and 18 dropped; LAZ is refused with how to decompress
// Headers are validated before anything is allocated: a header that claims more points than the
// file can hold is rejected, so memory stays bounded by the real size of the file.
// Every failure throws IoError with a one-line message naming the file, the field and the value.
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <optional>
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
  bool float32_coordinates = false;  ///< PLY float / PCD F4: the file rounds coordinates to float32
  /// float32 files: the spacing of float32 values at the largest coordinate magnitude, i.e. how far
  /// apart the file can place two points there (0.5 m at a UTM northing of 5.4e6 m); 0 for files
  /// with exact (text, double, scaled-integer) coordinates. MapAnalysis judges it against S.
  double coordinate_step_m = 0.0;
  /// .3dmap: the declared voxel grid, voxel centres 0 .. N-1 per axis (file frame). Known space by
  /// the format's definition (every voxel not listed is free), so it is the C-space of the map.
  std::optional<Aabb> declared_bounds;
};

/// Reads the points of a map file. Throws IoError.
RawCloud readPointCloudFile(const std::string& path);

/// Reads and cleans a map file: readPointCloudFile + PointCloudMap::fromPoints. If `file_info` is
/// given, it receives what the file said about itself (the RawCloud without its points: format,
/// CRS, unit factors, classes), for reports. Throws IoError (file problems) or MapError (no usable
/// points).
MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning = {}, RawCloud* file_info = nullptr);
/// The same, as the three views of makeMapViews (as read, certified, cleaned).
MapViews loadMapViews(const std::string& path, const CleaningOptions& cleaning = {}, RawCloud* file_info = nullptr);

/// The C-space box the map means: a box already in `options` (--bounds) is kept; else a file
/// that declares its grid (.3dmap) gives it, as known space. Then checks the box against the
/// map's scanned footprint (boundsProblem) and throws InvalidArgument with the reason, naming
/// `flag`, when a point cloud's box extends past it.
void applyMapBounds(AnalysisOptions& options, const RawCloud& file_info, const PointCloudMap& map,
                    const std::string& flag = "--bounds");

/// Binary little-endian PLY with double x,y,z and uchar red,green,blue: the map in grey and each
/// path in its colour (densified every `path_spacing_m` so it shows as a line). Local frame
/// points are written in the map file's frame (+ map offset) as double, so UTM coordinates keep
/// their precision and viewers show the scene where the map is; a header comment says so.
struct ColoredPath {
  Path points;                       ///< local frame
  std::uint8_t r = 255, g = 0, b = 0;
};
std::string scenePly(const PointCloudMap& map, const std::vector<ColoredPath>& paths, double path_spacing_m = 0.1);

/// A map file of `map`'s points in its file frame (the frame of path.csv) that loadMap reads back
/// to the same points, chosen by the extension of `file_name` (case-insensitive): `.ply` binary
/// little-endian with float x, y, z, or double where the map has an offset (UTM coordinates keep
/// their precision); `.xyz` / `.txt` (space-separated) or `.csv` (comma-separated) text with the
/// digits that read back to the same value. `note` (e.g. the CRS) goes into a comment line.
/// Throws InvalidArgument for any other extension.
std::string mapFileText(const PointCloudMap& map, const std::string& file_name, const std::string& note = "");
/// True if mapFileText writes this file name's extension (.ply .xyz .txt .csv, any case).
bool isMapFileTextName(const std::string& file_name);

/// Writes an ASCII XYZ file of the points (file coordinates): used to export generated maps.
std::string xyzText(const std::vector<Vec3f>& points, const Vec3& offset = Vec3::Zero());
/// Binary little-endian PLY (float x, y, z) of the points, for exporting generated maps.
std::string pointsPly(const std::vector<Vec3f>& points, const std::string& comment = "");

}  // namespace torrt
