#pragma once
// ASPRS LAS 1.0-1.4 (point data record formats 0-10), read by torrt itself.
// Points are X/Y/Z record integers x scale + offset, in the file's units and frame: readLas never
// rescales; it reports the unit factors (LasCrs) and leaves the scaling to the caller.
// The whole header, every VLR and EVLR header and the point block's extent are validated before
// anything is allocated: memory stays bounded by the real size of the file. Every failure throws
// IoError with a one-line message naming the file, the field and the value.
// A point format is read whatever version the header states (1.0-1.3 files with a later format
// are read as written); the version decides only the header's layout.
// LAZ (LASzip-compressed) files are recognised and rejected with a message saying how to
// decompress them.
#include "torrt/core/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace torrt {

/// What readLas keeps. A point is kept when its class is in keep_classes (or keep_classes is
/// empty) and not in drop_classes. Classes are the ASPRS codes: the low 5 bits of the
/// classification byte for formats 0-5, the whole byte for formats 6-10.
struct LasReadOptions {
  std::vector<std::uint8_t> keep_classes;         ///< empty: every class
  std::vector<std::uint8_t> drop_classes{7, 18};  ///< default: low noise (7) and high noise (18)
};

/// The public header block, as declared (after validation).
struct LasHeader {
  int version_major = 0;
  int version_minor = 0;
  int point_format = 0;             ///< 0-10
  std::uint16_t record_length = 0;  ///< bytes per point record (>= the format's base size)
  std::uint16_t header_size = 0;
  std::uint32_t point_data_offset = 0;
  std::uint64_t point_count = 0;  ///< the 64-bit count (1.4) or the legacy 32-bit count
  std::uint32_t vlr_count = 0;
  std::uint32_t evlr_count = 0;
  std::uint64_t evlr_offset = 0;  ///< 1.4: start of the first EVLR (0 if none)
  std::uint16_t global_encoding = 0;
  Vec3 scale = Vec3::Ones();
  Vec3 offset = Vec3::Zero();
  Aabb bounds;  ///< the header's min/max (file units; not checked against the points)
  std::string system_identifier;
  std::string generating_software;
};

/// One variable-length record (VLR or, with extended = true, EVLR).
struct LasVlr {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::uint64_t data_offset = 0;  ///< file offset of the payload
  std::uint64_t data_length = 0;
  bool extended = false;
};

/// The coordinate reference system as the GeoKey directory (VLR LASF_Projection 34735, with its
/// 34736 doubles and 34737 ASCII) and the OGC WKT record (LASF_Projection 2112) state it.
struct LasCrs {
  int epsg = 0;             ///< ProjectedCSTypeGeoKey, else GeographicTypeGeoKey, else the WKT's authority; 0: none
  std::string wkt;          ///< the WKT record's text ("" if absent)
  bool geographic = false;  ///< horizontal coordinates are angles: no length factor applies
  /// Metres per horizontal file unit: ProjLinearUnitsGeoKey (3076), else the WKT's linear UNIT,
  /// else 1. With the WKT global-encoding bit set (1.4), the WKT comes first.
  double horizontal_unit_to_m = 1.0;
  /// Metres per vertical file unit: VerticalUnitsGeoKey (4099), else the WKT's vertical UNIT,
  /// else the horizontal unit (files commonly state only the projected unit, e.g. Autzen in feet).
  double vertical_unit_to_m = 1.0;
  bool horizontal_unit_stated = false;  ///< false: no key or WKT names it (factor 1 assumed)
  bool vertical_unit_stated = false;    ///< false: taken from the horizontal unit
  std::string units_note;               ///< where the factors come from, one line
};

/// Header, records and CRS of a LAS file (no points read).
struct LasInfo {
  LasHeader header;
  std::vector<LasVlr> vlrs;  ///< VLRs then EVLRs, in file order
  LasCrs crs;
  std::string format;  ///< "las-1.2-pdrf3"
};

/// The points of a LAS file and what the class filter did.
struct LasCloud {
  LasInfo info;
  std::vector<Vec3> points;           ///< kept finite points, file units and frame
  std::vector<std::uint8_t> classes;  ///< class of each kept point (parallel to points)
  std::size_t non_finite_dropped = 0;
  std::array<std::uint64_t, 256> kept_by_class{};
  std::array<std::uint64_t, 256> dropped_by_class{};
};

/// Reads and validates the header, the VLRs, the EVLRs and the CRS. Throws IoError.
LasInfo readLasInfo(const std::string& path);

/// Reads a LAS file in one pass over its memory-mapped point block. Throws IoError (also for LAZ).
LasCloud readLas(const std::string& path, const LasReadOptions& options = {});

/// Base size in bytes of a point data record format (0-10); 0 for any other format.
std::size_t lasPointFormatSize(int point_format);

/// Metres per unit of an EPSG linear unit code (9001 metre, 9002 foot, 9003 US survey foot, ...);
/// 0 for a code it does not know.
double epsgLinearUnitToM(int code);

}  // namespace torrt
