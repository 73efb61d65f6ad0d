// The GeoJSON geofence reader: what it accepts, the one-line errors naming file, feature and
// field, and the conversion of zones to map metres.
#include "torrt/core/error.hpp"
#include "torrt/geo/geofence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace torrt;

namespace {

const char* kFences = R"({
  "type": "FeatureCollection",
  "features": [
    {"type": "Feature", "properties": {"type": "inclusion", "name": "site", "min_alt_m": -5, "max_alt_m": 80.5},
     "geometry": {"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.38, 52.01], [4.36, 51.99]]]}},
    {"type": "Feature", "properties": null,
     "geometry": {"type": "MultiPolygon", "coordinates": [
        [[[4.365, 51.995], [4.366, 51.995], [4.366, 51.996], [4.365, 51.995]]],
        [[[4.370, 52.000], [4.371, 52.000, 3.0], [4.371, 52.001], [4.370, 52.000]]]]}}
  ]
})";

// The message of the IoError `text` raises (or "" if none).
std::string errorOf(const std::string& text) {
  try {
    readGeofenceGeoJson(text, "fence.geojson");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

std::string oneFeature(const std::string& properties, const std::string& geometry) {
  return R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.38, 52.01], [4.36, 51.99]]]}},
    {"type": "Feature", "properties": )" +
         properties + R"(, "geometry": )" + geometry + "}]}";
}

const std::string kSquare =
    R"({"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.38, 52.01], [4.36, 51.99]]]})";

}  // namespace

TEST(GeofenceReader, ReadsPolygonsAndMultiPolygons) {
  const std::vector<GeoZone> zones = readGeofenceGeoJson(kFences, "fence.geojson");
  ASSERT_EQ(zones.size(), 3u);
  EXPECT_EQ(zones[0].kind, ZoneKind::Inclusion);
  EXPECT_EQ(zones[0].name, "site");
  EXPECT_EQ(zones[0].min_alt_m, -5.0);
  EXPECT_EQ(zones[0].max_alt_m, 80.5);
  ASSERT_EQ(zones[0].ring.size(), 3u);        // the closing position is dropped
  EXPECT_EQ(zones[0].ring[1].lon_deg, 4.38);  // [lon, lat]
  EXPECT_EQ(zones[0].ring[1].lat_deg, 51.99);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(zones[i].kind, ZoneKind::Exclusion);  // the default
    EXPECT_TRUE(std::isinf(zones[i].min_alt_m) && zones[i].min_alt_m < 0);
    EXPECT_TRUE(std::isinf(zones[i].max_alt_m) && zones[i].max_alt_m > 0);
  }
  EXPECT_EQ(zones[2].ring[0].lon_deg, 4.370);
}

TEST(GeofenceReader, AcceptsASingleFeatureOrABareGeometry) {
  EXPECT_EQ(readGeofenceGeoJson(kSquare, "f").size(), 1u);
  EXPECT_EQ(readGeofenceGeoJson(R"({"type": "Feature", "geometry": )" + kSquare + "}", "f").size(), 1u);
}

TEST(GeofenceReader, ErrorsNameTheFileTheFeatureAndTheField) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"{\"type\": ", "fence.geojson: not valid JSON"},
      {R"({"type": "FeatureCollection", "features": 3})", "fence.geojson: field 'features'"},
      {oneFeature("{}", "null"), "feature 1: field 'geometry'"},
      {oneFeature("{}", R"({"type": "Point", "coordinates": [4.3, 52.0]})"), "feature 1: field 'geometry.type'"},
      {oneFeature(R"({"type": "forbidden"})", kSquare), "feature 1: field 'properties.type'"},
      {oneFeature(R"({"min_alt_m": "low"})", kSquare), "feature 1: field 'properties.min_alt_m'"},
      {oneFeature(R"({"min_alt_m": 50, "max_alt_m": 10})", kSquare), "feature 1: field 'properties.max_alt_m'"},
      {oneFeature(R"({"name": 7})", kSquare), "feature 1: field 'properties.name'"},
      {oneFeature("[]", kSquare), "feature 1: field 'properties'"},
      {oneFeature(
           "{}",
           R"({"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.38, 52.01], [4.37, 52.0]]]})"),
       "feature 1: field 'geometry.coordinates[0]': the ring is not closed"},
      {oneFeature("{}", R"({"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.36, 51.99]]]})"),
       "feature 1: field 'geometry.coordinates[0]': a linear ring needs at least 4"},
      {oneFeature(
           "{}", R"({"type": "Polygon", "coordinates": [[[52.0, 95.0], [4.38, 51.99], [4.38, 52.01], [52.0, 95.0]]]})"),
       "feature 1: field 'geometry.coordinates[0][0]': longitude/latitude out of range"},
      {oneFeature(
           "{}", R"({"type": "Polygon", "coordinates": [[[4.36, "x"], [4.38, 51.99], [4.38, 52.01], [4.36, 51.99]]]})"),
       "feature 1: field 'geometry.coordinates[0][0]': expected a position"},
      {oneFeature("{}",
                  R"({"type": "Polygon", "coordinates": [[[4.36, 51.99], [4.38, 51.99], [4.38, 52.01], [4.36, 51.99]],
                              [[4.37, 52.0], [4.371, 52.0], [4.371, 52.001], [4.37, 52.0]]]})"),
       "feature 1: field 'geometry.coordinates': polygons with holes are not supported"},
      {oneFeature("{}", R"({"type": "MultiPolygon", "coordinates": []})"), "feature 1: field 'geometry.coordinates'"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "got: " << msg << "\nexpected: " << c.expected;
    EXPECT_EQ(msg.rfind("fence.geojson: ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;  // one line
  }
}

TEST(GeofenceReader, ZonesConvertToMapMetres) {
  const GeoTransform t("EPSG:28992", Vec3(85000.0, 446000.0, 0.0));
  // A zone drawn from known RD New corners, read back through GeoJSON.
  const std::vector<Vec3> corners = {{85000.0, 446000.0, 0.0}, {85200.0, 446000.0, 0.0}, {85200.0, 446150.0, 0.0}};
  std::string ring;
  for (const Vec3& c : corners) {
    const LonLat ll = t.toLonLat(c);
    char buf[80];
    std::snprintf(buf, sizeof buf, "[%.12f, %.12f], ", ll.lon_deg, ll.lat_deg);
    ring += buf;
  }
  const LonLat first = t.toLonLat(corners[0]);
  char close[80];
  std::snprintf(close, sizeof close, "[%.12f, %.12f]", first.lon_deg, first.lat_deg);
  const std::string text =
      R"({"type": "Feature", "properties": {"max_alt_m": 40}, "geometry": {"type": "Polygon", "coordinates": [[)" +
      ring + close + "]]}}";
  const std::vector<MapZone> zones = zonesToMap(readGeofenceGeoJson(text, "f"), t);
  ASSERT_EQ(zones.size(), 1u);
  ASSERT_EQ(zones[0].ring_m.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT((zones[0].ring_m[i] - corners[i].head<2>()).norm(), 1e-3) << i;
  }
  EXPECT_EQ(zones[0].max_alt_m, 40.0);
  EXPECT_EQ(zones[0].kind, ZoneKind::Exclusion);
}
