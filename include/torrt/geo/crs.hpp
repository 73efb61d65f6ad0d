#pragma once
// The map's coordinate reference system and its link to WGS84 longitude/latitude (through PROJ,
// which stays private to the library).
//
// Frames. "Map metres" are the map file's coordinates in metres: easting, northing and height of
// the map's CRS, after the map's unit factor (PointCloudMap::toFile of a local point). A CRS whose
// axes are in feet is handled here: its unit is read from PROJ and applied before the transform.
//
// Horizontal: one PROJ operation from the horizontal part of the CRS to EPSG:4326 (WGS 84), in
// longitude/latitude order (proj_normalize_for_visualization). PROJ may know several (one per area
// of validity); the one it chooses at the reference point given to the constructor is used for
// every point, so a mission never mixes operations, and its name, definition and stated accuracy
// are reported.
//
// Vertical: map heights are in the CRS's vertical datum (NAP, NAVD88, ...) or in an unknown one
// when the CRS is 2D (EPSG:28992 alone). Absolute altitudes (height above the WGS84 ellipsoid and
// above mean sea level, EGM96) are offered only when PROJ converts the heights offline with no
// ballpark step and with every grid it needs installed; otherwise hasAbsoluteAltitude() is false,
// the absolute queries throw, and the exports fall back to altitudes relative to home. A ballpark
// vertical step (ellipsoid height := NAP height) would be tens of metres off, so it is never used.
//
// Queries are const and may be called from several threads (PROJ's objects are guarded inside).
#include "torrt/core/types.hpp"

#include <memory>
#include <string>

namespace torrt {

/// A WGS84 horizontal position [degrees].
struct LonLat {
  double lon_deg = 0.0;
  double lat_deg = 0.0;
};

/// What the transform does, for plan.json. Accuracies < 0 mean "PROJ states none".
struct GeoTransformReport {
  std::string source_crs;       ///< the CRS as given ("EPSG:28992", WKT, ...)
  std::string source_crs_name;  ///< PROJ's name for it ("Amersfoort / RD New")
  std::string target_crs = "EPSG:4326 (WGS 84), longitude/latitude";
  double crs_unit_m = 1.0;            ///< metres per horizontal CRS unit (0.3048006... for ftUS)
  std::string horizontal_operation;   ///< name of the PROJ operation used
  std::string horizontal_definition;  ///< its PROJ string
  double horizontal_accuracy_m = -1.0;
  bool horizontal_ballpark = false;  ///< the operation ignores a datum shift (metres to 100s of metres off)
  bool absolute_altitude = false;    ///< heights convert to ellipsoid and EGM96 heights
  std::string vertical_operation;    ///< name of the operation to EGM96 heights (when absolute)
  double vertical_accuracy_m = -1.0;
  std::string ellipsoid_operation;  ///< name of the operation to WGS84 ellipsoid heights (when absolute)
  double ellipsoid_accuracy_m = -1.0;
  std::string vertical_note;  ///< what was done with heights, and why
};

/// A map CRS tied to WGS84. Move-only.
class GeoTransform {
 public:
  /// crs: "EPSG:N", "EPSG:N+M" (compound: horizontal + vertical), WKT or a PROJ string; its
  /// horizontal part must be projected (metres or feet). reference_m: a point of the map (the
  /// start) in map metres, which selects the operation. Throws InvalidArgument when PROJ does not
  /// know the CRS, it is not projected, or no operation reaches WGS84 at the reference point.
  GeoTransform(const std::string& crs, const Vec3& reference_m);
  ~GeoTransform();
  GeoTransform(GeoTransform&&) noexcept;
  GeoTransform& operator=(GeoTransform&&) noexcept;
  GeoTransform(const GeoTransform&) = delete;
  GeoTransform& operator=(const GeoTransform&) = delete;

  const GeoTransformReport& report() const;
  bool hasAbsoluteAltitude() const;

  /// Horizontal position of a point in map metres (its height is not used).
  LonLat toLonLat(const Vec3& p_m) const;
  /// Inverse: map metres of a WGS84 position; z_map_m (a map height) is passed through.
  Vec3 fromLonLat(const LonLat& ll, double z_map_m) const;

  /// Height above the WGS84 ellipsoid [m]. Throws InvalidArgument when !hasAbsoluteAltitude().
  double ellipsoidHeight(const Vec3& p_m) const;
  /// Height above mean sea level (EGM96) [m]. Throws InvalidArgument when !hasAbsoluteAltitude().
  double mslHeight(const Vec3& p_m) const;
  /// Inverse of mslHeight: map metres of a WGS84 position and EGM96 height. Throws
  /// InvalidArgument when !hasAbsoluteAltitude().
  Vec3 fromLonLatMsl(const LonLat& ll, double msl_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torrt
