// GeoJSON geofence reader (nlohmann-json) and the conversion of zones to map metres.
#include "torrt/geo/geofence.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace torrt {
namespace {

using Json = nlohmann::json;

// Throws the one-line error of a feature's field.
class FenceErrors {
 public:
  explicit FenceErrors(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(std::size_t feature, const std::string& field, const std::string& what) const {
    throw IoError(file_ + ": feature " + std::to_string(feature) + ": field '" + field + "': " + what);
  }

 private:
  std::string file_;
};

std::string shown(const Json& j) { return printableExcerpt(j.dump(), 40); }

LonLat readPosition(const Json& p, const FenceErrors& err, std::size_t f, const std::string& field) {
  if (!p.is_array() || p.size() < 2 || p.size() > 3 || !p[0].is_number() || !p[1].is_number()) {
    err.fail(f, field, "expected a position [lon, lat] or [lon, lat, alt], got " + shown(p));
  }
  const LonLat ll{p[0].get<double>(), p[1].get<double>()};
  if (!(std::fabs(ll.lon_deg) <= 180.0) || !(std::fabs(ll.lat_deg) <= 90.0)) {
    err.fail(f, field, "longitude/latitude out of range (RFC 7946 order is [lon, lat]), got " + shown(p));
  }
  return ll;
}

// One GeoJSON Polygon's coordinates -> the exterior ring, not closed.
std::vector<LonLat> readPolygon(const Json& rings, const FenceErrors& err, std::size_t f, const std::string& field) {
  if (!rings.is_array() || rings.empty()) {
    err.fail(f, field, "expected an array of linear rings, got " + shown(rings));
  }
  if (rings.size() > 1) {
    err.fail(f, field, "polygons with holes are not supported (" + std::to_string(rings.size() - 1) + " hole(s))");
  }
  const Json& ring = rings[0];
  const std::string rfield = field + "[0]";
  if (!ring.is_array() || ring.size() < 4) {
    err.fail(f, rfield, "a linear ring needs at least 4 positions, got " + shown(ring));
  }
  std::vector<LonLat> out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    out.push_back(readPosition(ring[i], err, f, rfield + "[" + std::to_string(i) + "]"));
  }
  if (out.front().lon_deg != out.back().lon_deg || out.front().lat_deg != out.back().lat_deg) {
    err.fail(f, rfield, "the ring is not closed (its last position must repeat the first)");
  }
  out.pop_back();
  return out;
}

double readAltitude(const Json& props, const char* key, double fallback, const FenceErrors& err, std::size_t f) {
  if (!props.contains(key) || props[key].is_null()) {
    return fallback;
  }
  const Json& v = props[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    err.fail(f, std::string("properties.") + key, "expected a number [m], got " + shown(v));
  }
  return v.get<double>();
}

void readFeature(const Json& feature, std::size_t f, const FenceErrors& err, std::vector<GeoZone>& zones) {
  if (!feature.is_object()) {
    err.fail(f, "type", "expected a Feature object, got " + shown(feature));
  }
  const bool bare = feature.value("type", Json()).is_string() && feature["type"] != "Feature";
  const Json& geometry = bare ? feature : (feature.contains("geometry") ? feature["geometry"] : Json());
  if (!geometry.is_object()) {
    err.fail(f, "geometry", "expected a Polygon or MultiPolygon geometry, got " + shown(geometry));
  }
  static const Json kEmpty = Json::object();
  const Json& props =
      (!bare && feature.contains("properties") && feature["properties"].is_object()) ? feature["properties"] : kEmpty;
  if (!bare && feature.contains("properties") && !feature["properties"].is_null() &&
      !feature["properties"].is_object()) {
    err.fail(f, "properties", "expected an object, got " + shown(feature["properties"]));
  }
  GeoZone zone;
  if (props.contains("type")) {
    const Json& t = props["type"];
    if (t == "inclusion") {
      zone.kind = ZoneKind::Inclusion;
    } else if (t != "exclusion") {
      err.fail(f, "properties.type", "expected \"exclusion\" or \"inclusion\", got " + shown(t));
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  zone.min_alt_m = readAltitude(props, "min_alt_m", -inf, err, f);
  zone.max_alt_m = readAltitude(props, "max_alt_m", inf, err, f);
  if (zone.min_alt_m > zone.max_alt_m) {
    err.fail(f, "properties.max_alt_m", "is below min_alt_m (" + shown(props["min_alt_m"]) + ")");
  }
  if (props.contains("name")) {
    if (!props["name"].is_string()) {
      err.fail(f, "properties.name", "expected a string, got " + shown(props["name"]));
    }
    zone.name = props["name"].get<std::string>();
  }
  const Json type = geometry.value("type", Json());
  const Json& coords = geometry.contains("coordinates") ? geometry["coordinates"] : Json();
  if (type == "Polygon") {
    zone.ring = readPolygon(coords, err, f, "geometry.coordinates");
    zones.push_back(zone);
  } else if (type == "MultiPolygon") {
    if (!coords.is_array() || coords.empty()) {
      err.fail(f, "geometry.coordinates", "expected an array of polygons, got " + shown(coords));
    }
    for (std::size_t k = 0; k < coords.size(); ++k) {
      GeoZone part = zone;
      part.ring = readPolygon(coords[k], err, f, "geometry.coordinates[" + std::to_string(k) + "]");
      zones.push_back(part);
    }
  } else {
    err.fail(f, "geometry.type", "expected \"Polygon\" or \"MultiPolygon\", got " + shown(type));
  }
}

}  // namespace

std::vector<GeoZone> readGeofenceGeoJson(const std::string& text, const std::string& file_name) {
  const FenceErrors err(file_name);
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw IoError(file_name + ": not valid JSON at byte " + std::to_string(e.byte));
  }
  std::vector<GeoZone> zones;
  if (doc.is_object() && doc.value("type", Json()) == "FeatureCollection") {
    const Json& features = doc.contains("features") ? doc["features"] : Json();
    if (!features.is_array()) {
      throw IoError(file_name + ": field 'features': expected an array, got " + shown(features));
    }
    for (std::size_t f = 0; f < features.size(); ++f) {
      readFeature(features[f], f, err, zones);
    }
  } else {
    readFeature(doc, 0, err, zones);
  }
  return zones;
}

std::vector<MapZone> zonesToMap(const std::vector<GeoZone>& zones, const GeoTransform& transform) {
  std::vector<MapZone> out;
  out.reserve(zones.size());
  for (const GeoZone& z : zones) {
    MapZone mz;
    mz.kind = z.kind;
    mz.min_alt_m = z.min_alt_m;
    mz.max_alt_m = z.max_alt_m;
    mz.name = z.name;
    for (const LonLat& ll : z.ring) {
      mz.ring_m.push_back(transform.fromLonLat(ll, 0.0).head<2>());
    }
    out.push_back(std::move(mz));
  }
  return out;
}

}  // namespace torrt
