#pragma once
// Map files. Formats, chosen by extension (case-insensitive):
//   .ply  ASCII / binary little- and big-endian, float, double or integer (char ... uint32, scale 1)
//         x, y, z (read by torrt from the bytes it validated: the file is read once); a vertex
//         property `classification` (PDAL; CloudCompare's `scalar_Classification`; any case, any
//         scalar type holding codes 0-255) is filtered as LAS classes are, noise 7 and 18 dropped
//   .pcd  ascii / binary / binary_compressed (LZF): float32, float64 or integer (TYPE I/U) x, y, z,
//         read by torrt
//   .xyz .txt .csv  plain text, one point a line, "x y z" or "x,y,z" (extra columns ignored;
//                   '#' comments and one non-numeric header line allowed; '.' is the decimal
//                   mark: a line with decimal commas is refused, never misread)
//   .3dmap  Warframe voxel maps (Brewer & Sturtevant 2018): blocked voxel centres
//   .las    LAS 1.0-1.4, point formats 0-10 (io/las.hpp): scaled to metres by the file's units
//           (GeoKeys or WKT), noise classes 7 and 18 dropped; LAZ is refused with how to decompress
// Headers are validated before anything is allocated: a header that claims more points than the
// file can hold is rejected, so memory stays bounded by the real size of the file. A file is read
// from a memory mapping. loadMap and loadMapViews convert a binary body straight to the map's
// local float points, with the origin guessed from its first point; the body is decoded a second
// time only when the bounds fix another origin. So no double copy of a large cloud is held.
// readPointCloudFile keeps the double points.
// Every failure throws IoError with a one-line message naming the file, the field and the value.
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/types.hpp"
#include "torrt/io/scene_html.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace torrt {

struct RawCloud {
  std::vector<Vec3> points;  ///< finite points, file frame, in metres (file units x the unit factors)
  std::size_t non_finite_dropped = 0;
  std::string format;               ///< "ply-binary_little_endian", "pcd-binary_compressed", "las-1.2-pdrf3", ...
  std::string crs;                  ///< "EPSG:N", the file's WKT, or "" where the file states none
  double unit_to_m = 1.0;           ///< metres per horizontal file unit, applied to x and y
  double vertical_unit_to_m = 1.0;  ///< metres per vertical file unit, applied to z
  std::string units_note;           ///< where the unit factors come from ("" for formats without metadata)
  std::size_t class_dropped = 0;    ///< LAS, classified PLY: points dropped by their classification
  std::string classes_note;  ///< LAS, classified PLY: which classes were dropped and kept ("" if no file has classes)
  bool classes_requested = false;    ///< --classes / --drop-classes changed the default class filter
  std::vector<std::string> files;    ///< the files read (several for tiles)
  std::size_t crop_dropped = 0;      ///< points outside MapReadOptions::crop
  bool float32_coordinates = false;  ///< PLY float / PCD F4: the file rounds coordinates to float32
  /// float32 files: the spacing of float32 values at the largest coordinate magnitude, i.e. how far
  /// apart the file can place two points there (0.5 m at a UTM northing of 5.4e6 m); 0 for files
  /// with exact (text, double, scaled-integer) coordinates. MapAnalysis judges it against S.
  double coordinate_step_m = 0.0;
  /// .3dmap: the declared voxel grid, voxel centres 0 .. N-1 per axis (file frame). Known space by
  /// the format's definition (every voxel not listed is free), so it is the C-space of the map.
  std::optional<Aabb> declared_bounds;
};

/// The ASPRS noise classes, dropped by default: low noise (7) and high noise (18).
std::vector<std::uint8_t> noiseClasses();

/// How map files are read. The defaults read every file as it is (noise classes dropped from LAS and
/// classified PLY files).
struct MapReadOptions {
  /// Classes to keep (empty: every class) and to drop (a class in both is dropped), for LAS files
  /// and PLY files with a `classification` vertex property. Other files carry no classes: a
  /// request (classes_requested) on them is an error naming the file and what it lacks.
  std::vector<std::uint8_t> keep_classes;
  std::vector<std::uint8_t> drop_classes = noiseClasses();
  bool classes_requested = false;  ///< the user changed keep/drop (recorded in reports)
  /// Metres per horizontal / vertical file unit for files that state no unit (PLY, PCD, XYZ, .3dmap,
  /// LAS without a unit key). A LAS file that states its unit keeps it; a given factor that
  /// disagrees with it is an error naming the file and both factors. 0: not given (1).
  double unit_to_m = 0.0;
  double vertical_unit_to_m = 0.0;  ///< 0: the horizontal factor
  /// Keep only points inside this box (file frame, metres, i.e. after the unit factors); empty:
  /// every point.
  Aabb crop;
  /// Print a progress line on stderr, after each file, once the read has taken over 1 s, and only
  /// when stderr is a terminal (never into logs or pipes).
  bool progress = false;
};

/// Parses a unit: "m", "ft" (international foot, 0.3048 m), "us-ft" (US survey foot, 1200/3937 m)
/// or a positive number of metres per unit. Throws InvalidArgument naming `what` and the value.
double parseUnitToM(const std::string& text, const std::string& what);
/// Parses a class list "2,6,9" (codes 0-255) or "none". Throws InvalidArgument naming `what`.
std::vector<std::uint8_t> parseClassList(const std::string& text, const std::string& what);
/// The map files named by `paths`: a file as given, a directory as its map files (known
/// extensions, sorted by name; none is an error). Other files of a directory (readme.md, .json)
/// are ignored; a text file of a directory (.xyz .txt .csv) that holds no point (a readme.txt) is
/// an error naming it, as is one with a non-point line before its first point. Throws IoError.
std::vector<std::string> expandMapPaths(const std::vector<std::string>& paths);

/// A map cropped to `crop` (file frame, x and y only; every height is kept) is complete only away
/// from the crop's edges: the box a planner may use is `crop` shrunk horizontally by S plus one
/// height cell (`keep_m`), so every point within S of the box, and every height-raster cell such
/// a point falls in, was loaded. Empty if the crop is narrower than 2 keep_m.
Aabb cropPlanningBox(const Aabb& crop, double keep_m);
/// The --crop-margin box: the horizontal box of `points` grown by margin_m, all heights.
Aabb cropBoxAround(const std::vector<Vec3>& points, double margin_m);

/// Reads the points of a map file. Throws IoError.
RawCloud readPointCloudFile(const std::string& path);
RawCloud readPointCloudFile(const std::string& path, const MapReadOptions& options);
/// Reads tiles into one cloud, in the order given. Every file must state the same CRS and unit
/// factors (a file that states no CRS agrees with any); else IoError naming both files.
RawCloud readPointCloudFiles(const std::vector<std::string>& paths, const MapReadOptions& options);

/// Reads and cleans a map file: readPointCloudFile + PointCloudMap::fromPoints. If `file_info` is
/// given, it receives what the file said about itself (the RawCloud without its points: format,
/// CRS, unit factors, classes), for reports. Throws IoError (file problems) or MapError (no usable
/// points).
MapPtr loadMap(const std::string& path, const CleaningOptions& cleaning = {}, RawCloud* file_info = nullptr);
/// The same for tiles and read options (readPointCloudFiles); the map's source is the paths joined by ", ".
MapPtr loadMap(const std::vector<std::string>& paths, const CleaningOptions& cleaning, const MapReadOptions& options,
               RawCloud* file_info = nullptr);
/// The same, as the three views of makeMapViews (as read, certified, cleaned).
MapViews loadMapViews(const std::string& path, const CleaningOptions& cleaning = {}, RawCloud* file_info = nullptr);
MapViews loadMapViews(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                      const MapReadOptions& options, RawCloud* file_info = nullptr);

/// The C-space box the map means: a box already in `options` (--bounds) is kept; else a file
/// that declares its grid (.3dmap) gives it, as known space. Then checks the box against the
/// map's scanned footprint (boundsProblem) and throws InvalidArgument with the reason, naming
/// `flag`, when a point cloud's box extends past it.
void applyMapBounds(AnalysisOptions& options, const RawCloud& file_info, const PointCloudMap& map,
                    const std::string& flag = "--bounds");

/// Binary little-endian PLY with x,y,z and uchar red,green,blue: the map in grey and each path in
/// its colour (densified every `path_spacing_m` so it shows as a line). Points are written in the
/// map file's frame (local + map offset), so viewers show the scene where the map is; a header
/// comment says so. With an offset (UTM-sized coordinates) they are double and keep their
/// precision; without one they are float, the map's own points exactly (the paths to float
/// precision, under 1 mm within 8 km of the origin). The
/// map's points are those of scene.html: all of them up to max_map_points, else decimateScene's
/// (the first point of each cell of a voxel grid that keeps at most that many), and then a
/// header comment says how many of how many points on which grid.
struct ColoredPath {
  Path points;  ///< local frame
  std::uint8_t r = 255, g = 0, b = 0;
};
std::string scenePly(const PointCloudMap& map, const std::vector<ColoredPath>& paths, double path_spacing_m = 0.1,
                     std::size_t max_map_points = kSceneHtmlMaxMapPoints);
/// The same with the map's points already decimated (decimateScene of map.points()), shared
/// with scene.html.
std::string scenePly(const PointCloudMap& map, const SceneCloud& cloud, const std::vector<ColoredPath>& paths,
                     double path_spacing_m = 0.1);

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
