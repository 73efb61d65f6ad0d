// The CRS of a LAS file: the GeoTIFF key directory (LASF_Projection 34735, with 34736 doubles) and
// the OGC WKT record (LASF_Projection 2112), reduced to an EPSG code and metres per file unit.
#include "las_detail.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

namespace torrt {

double epsgLinearUnitToM(int code) {
  switch (code) {
    case 9001:
      return 1.0;  // metre
    case 9002:
      return 0.3048;  // international foot
    case 9003:
      return 1200.0 / 3937.0;  // US survey foot
    case 9005:
      return 0.3047972654;  // Clarke's foot
    case 9014:
      return 1.8288;  // fathom
    case 9030:
      return 1852.0;  // nautical mile
    case 9036:
      return 1000.0;  // kilometre
    case 9093:
      return 1609.344;  // statute mile
    case 9096:
      return 0.9144;  // yard
    default:
      return 0.0;
  }
}

namespace las_detail {
namespace {

constexpr std::uint16_t kGeoKeyDirectory = 34735, kGeoDoubleParams = 34736, kWkt = 2112;
constexpr int kUserDefined = 32767;
constexpr std::uint16_t kGlobalEncodingWkt = 1u << 4;

/// What the GeoKey directory states (0: key absent).
struct GeoKeys {
  bool present = false;
  int model_type = 0;         // GTModelTypeGeoKey 1024: 1 projected, 2 geographic, 3 geocentric
  int geographic_type = 0;    // GeographicTypeGeoKey 2048
  int projected_type = 0;     // ProjectedCSTypeGeoKey 3072
  int proj_units = 0;         // ProjLinearUnitsGeoKey 3076
  double proj_unit_size = 0;  // ProjLinearUnitSizeGeoKey 3077 [m], for proj_units 32767
  int vertical_units = 0;     // VerticalUnitsGeoKey 4099
};

const LasVlr* findRecord(const LasInfo& info, std::uint16_t id) {
  for (const LasVlr& v : info.vlrs)
    if (v.user_id == "LASF_Projection" && v.record_id == id) return &v;
  return nullptr;
}

GeoKeys readGeoKeys(const std::string& path, const std::uint8_t* data, const LasInfo& info) {
  GeoKeys k;
  const LasVlr* dir = findRecord(info, kGeoKeyDirectory);
  if (!dir) return k;
  k.present = true;
  const std::uint8_t* p = data + dir->data_offset;
  if (dir->data_length < 8)
    fail(path, "GeoKeyDirectory (VLR 34735): record length " + std::to_string(dir->data_length) +
                   " is below its 8-byte header");
  const std::uint64_t n = u16(p + 6);
  if (8 + 8 * n > dir->data_length)
    fail(path, "GeoKeyDirectory (VLR 34735): " + std::to_string(n) + " keys need " + std::to_string(8 + 8 * n) +
                   " bytes, the record has " + std::to_string(dir->data_length));
  const LasVlr* doubles = findRecord(info, kGeoDoubleParams);
  const std::uint64_t n_doubles = doubles ? doubles->data_length / 8 : 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* e = p + 8 + 8 * i;
    const int id = u16(e), location = u16(e + 2), value = u16(e + 6);
    if (id == 3077 && location == kGeoDoubleParams) {
      if (static_cast<std::uint64_t>(value) >= n_doubles)
        fail(path, "GeoKey ProjLinearUnitSizeGeoKey (3077): index " + std::to_string(value) + " is outside the " +
                       std::to_string(n_doubles) + " GeoDoubleParams (VLR 34736)");
      k.proj_unit_size = f64(data + doubles->data_offset + 8 * static_cast<std::uint64_t>(value));
      continue;
    }
    int* target = id == 1024   ? &k.model_type
                  : id == 2048 ? &k.geographic_type
                  : id == 3072 ? &k.projected_type
                  : id == 3076 ? &k.proj_units
                  : id == 4099 ? &k.vertical_units
                               : nullptr;
    if (!target) continue;
    if (location != 0)
      fail(path, "GeoKey " + std::to_string(id) + ": stored in tag " + std::to_string(location) +
                     ", expected a SHORT value (tag location 0)");
    *target = value;
  }
  return k;
}

/// Metres per unit of a GeoKey unit code; throws for a code it does not know.
double keyUnit(const std::string& path, const char* key, int code, double user_size) {
  if (code == kUserDefined) {
    if (!std::isfinite(user_size) || user_size <= 0)
      fail(path, std::string("GeoKey ") + key + " = 32767 (user-defined) without a positive ProjLinearUnitSizeGeoKey");
    return user_size;
  }
  const double f = epsgLinearUnitToM(code);
  if (f == 0)
    fail(path, std::string("GeoKey ") + key + " = " + std::to_string(code) + ": not a linear unit torrt knows");
  return f;
}

std::string metres(double f) {
  std::ostringstream s;
  s.precision(10);
  s << f << " m";
  return s.str();
}

/// One source's statement of a unit factor: 0 = not stated.
struct Stated {
  double factor = 0;
  std::string from;
};

}  // namespace

LasCrs parseLasCrs(const std::string& path, const std::uint8_t* data, const LasInfo& info) {
  LasCrs crs;
  const GeoKeys keys = readGeoKeys(path, data, info);
  WktUnits wkt;
  bool has_wkt = false;
  if (const LasVlr* w = findRecord(info, kWkt)) {
    crs.wkt = fixedString(data + w->data_offset, w->data_length);
    while (!crs.wkt.empty() && std::isspace(static_cast<unsigned char>(crs.wkt.back()))) crs.wkt.pop_back();
    has_wkt = !crs.wkt.empty();
    if (has_wkt) wkt = parseWktUnits(path, crs.wkt);
  }
  // LAS 1.4 says the WKT is the CRS when the global-encoding WKT bit is set; else the GeoKeys are.
  const bool wkt_first = has_wkt && (!keys.present || (info.header.global_encoding & kGlobalEncodingWkt));

  Stated key_h, key_v, wkt_h, wkt_v;
  if (keys.proj_units)
    key_h = {keyUnit(path, "ProjLinearUnitsGeoKey (3076)", keys.proj_units, keys.proj_unit_size),
             "ProjLinearUnitsGeoKey " + std::to_string(keys.proj_units)};
  if (keys.vertical_units)
    key_v = {keyUnit(path, "VerticalUnitsGeoKey (4099)", keys.vertical_units, 0),
             "VerticalUnitsGeoKey " + std::to_string(keys.vertical_units)};
  if (wkt.horizontal_unit_to_m > 0) wkt_h = {wkt.horizontal_unit_to_m, "WKT UNIT"};
  if (wkt.vertical_unit_to_m > 0) wkt_v = {wkt.vertical_unit_to_m, "WKT vertical UNIT"};
  const Stated& h = wkt_first ? (wkt_h.factor > 0 ? wkt_h : key_h) : (key_h.factor > 0 ? key_h : wkt_h);
  const Stated& v = wkt_first ? (wkt_v.factor > 0 ? wkt_v : key_v) : (key_v.factor > 0 ? key_v : wkt_v);

  const int key_epsg = keys.projected_type > 0 && keys.projected_type < kUserDefined     ? keys.projected_type
                       : keys.geographic_type > 0 && keys.geographic_type < kUserDefined ? keys.geographic_type
                                                                                         : 0;
  crs.epsg = wkt_first ? (wkt.epsg ? wkt.epsg : key_epsg) : (key_epsg ? key_epsg : wkt.epsg);
  const bool key_geographic =
      keys.model_type == 2 || (keys.model_type == 0 && keys.geographic_type && !keys.projected_type);
  crs.geographic = wkt_first ? wkt.geographic : (keys.present ? key_geographic : wkt.geographic);

  crs.horizontal_unit_stated = h.factor > 0;
  crs.horizontal_unit_to_m = crs.horizontal_unit_stated ? h.factor : 1.0;
  crs.vertical_unit_stated = v.factor > 0;
  crs.vertical_unit_to_m = crs.vertical_unit_stated ? v.factor : crs.horizontal_unit_to_m;
  const std::string unstated = crs.geographic ? "angles (geographic CRS), factor 1" : "not stated (1 m assumed)";
  crs.units_note = "horizontal: " + (crs.horizontal_unit_stated ? h.from + " (" + metres(h.factor) + ")" : unstated) +
                   "; vertical: " +
                   (crs.vertical_unit_stated ? v.from + " (" + metres(v.factor) + ")"
                                             : std::string("not stated, same as horizontal"));
  return crs;
}

}  // namespace las_detail
}  // namespace torrt
