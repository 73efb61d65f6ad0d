// The GIS exports: GeoJSON (RFC 7946) and KML 2.2. Both carry absolute heights only where the
// datum converts (GeoJSON: above the WGS84 ellipsoid, KML: above mean sea level); otherwise
// GeoJSON positions are 2D with the altitudes relative to home in the properties, and KML uses
// relativeToGround with the heights above home.
#include "torrt/geo/mission.hpp"

#include "geo/geo_format.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace torrt {
namespace {

using namespace geo_detail;  // fixed, rounded, kDegreeDecimals, kMetreDecimals, ...
using Json = nlohmann::ordered_json;

Json optionalMetres(double v) { return std::isfinite(v) ? Json(rounded(v, kMetreDecimals)) : Json(nullptr); }

Json position(const GeoMission& m, const GeoWaypoint& w) {
  Json p = Json::array({rounded(w.ll.lon_deg, kDegreeDecimals), rounded(w.ll.lat_deg, kDegreeDecimals)});
  if (m.has_ellipsoid_heights) {
    p.push_back(rounded(w.alt_ellipsoid_m, kMetreDecimals));
  }
  return p;
}

Json feature(Json geometry, Json properties) {
  return Json{{"type", "Feature"}, {"geometry", std::move(geometry)}, {"properties", std::move(properties)}};
}

Json pointProperties(const GeoMission& m, const GeoWaypoint& w, const char* role) {
  Json p{{"role", role}, {"alt_rel_home_m", rounded(w.alt_rel_home_m, kMetreDecimals)}};
  if (m.has_ellipsoid_heights) {
    p["alt_msl_m"] = rounded(w.alt_msl_m, kMetreDecimals);
    p["alt_ellipsoid_m"] = rounded(w.alt_ellipsoid_m, kMetreDecimals);
  }
  return p;
}

std::string xmlEscaped(const std::string& s) {
  std::string out;
  for (const char c : validUtf8(s)) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? '?' : c;
    }
  }
  return out;
}

std::string kmlCoordinate(double lon, double lat, double alt) {
  return fixed(lon, kDegreeDecimals) + "," + fixed(lat, kDegreeDecimals) + "," + fixed(alt, kMetreDecimals);
}

std::string bandText(const GeoMission& m, const GeoZone& z) {
  const auto bound = [&](double map_h) {
    return std::isfinite(map_h) ? fixed(geo_detail::bandRelativeToHome(m, map_h), kMetreDecimals) + " m"
                                : std::string(map_h < 0 ? "-inf" : "+inf");
  };
  return "altitude band relative to home: [" + bound(z.min_alt_m) + ", " + bound(z.max_alt_m) + "]";
}

}  // namespace

std::string pathGeoJson(const GeoMission& m) {
  const std::string reference = m.has_ellipsoid_heights
                                    ? "positions: height above the WGS84 ellipsoid [m]"
                                    : "positions: 2D (the map's heights do not convert to the WGS84 "
                                      "ellipsoid); alt_rel_home_m: altitude relative to home [m]";
  Json features = Json::array();
  Json line = Json::array();
  Json rel = Json::array();
  for (const GeoWaypoint& w : m.waypoints) {
    line.push_back(position(m, w));
    rel.push_back(rounded(w.alt_rel_home_m, kMetreDecimals));
  }
  features.push_back(
      feature(Json{{"type", "LineString"}, {"coordinates", line}},
              Json{{"role", "path"}, {"name", m.name}, {"altitude_reference", reference}, {"alt_rel_home_m", rel}}));
  features.push_back(
      feature(Json{{"type", "Point"}, {"coordinates", position(m, m.home)}}, pointProperties(m, m.home, "home")));
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    Json props = pointProperties(m, m.waypoints[i], "waypoint");
    props["index"] = i;
    features.push_back(feature(Json{{"type", "Point"}, {"coordinates", position(m, m.waypoints[i])}}, props));
  }
  for (const GeoZone& z : m.zones) {
    Json ring = Json::array();
    for (const LonLat& ll : geo_detail::closedCounterClockwise(z.ring)) {
      ring.push_back(Json::array({rounded(ll.lon_deg, kDegreeDecimals), rounded(ll.lat_deg, kDegreeDecimals)}));
    }
    Json props{{"role", "zone"},
               {"type", z.kind == ZoneKind::Inclusion ? "inclusion" : "exclusion"},
               {"name", z.name},
               {"min_alt_m", optionalMetres(z.min_alt_m)},
               {"max_alt_m", optionalMetres(z.max_alt_m)},
               {"min_alt_rel_home_m", optionalMetres(geo_detail::bandRelativeToHome(m, z.min_alt_m))},
               {"max_alt_rel_home_m", optionalMetres(geo_detail::bandRelativeToHome(m, z.max_alt_m))}};
    features.push_back(feature(Json{{"type", "Polygon"}, {"coordinates", Json::array({ring})}}, props));
  }
  Json doc{{"type", "FeatureCollection"}, {"features", features}};
  return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string pathKml(const GeoMission& m) {
  // KML's relativeToGround means above the terrain below each vertex: absolute heights where the
  // datum converts, else the heights above the scanned ground below each vertex, else (no ground
  // known) the heights above home, said so.
  const bool absolute = m.has_ellipsoid_heights;
  bool ground = !m.waypoints.empty();
  for (const GeoWaypoint& w : m.waypoints) ground = ground && std::isfinite(w.alt_above_ground_m);
  const std::string mode = absolute ? "absolute" : "relativeToGround";
  const auto alt = [&](const GeoWaypoint& w) {
    return absolute ? w.alt_msl_m : ground ? w.alt_above_ground_m : w.alt_rel_home_m;
  };
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
  out += "  <name>" + xmlEscaped(m.name) + "</name>\n";
  out += "  <description>" +
         std::string(absolute ? "altitudes above mean sea level (EGM96)"
                     : ground ? "heights above the scanned ground below each vertex (the map's 2nd-percentile height "
                                "within 16 m), as relativeToGround means; the mission files' altitudes are relative "
                                "to home instead"
                              : "altitudes relative to home (the takeoff point), not to the terrain below "
                                "each vertex; a viewer draws them above its own terrain") +
         "</description>\n";
  out += "  <Placemark>\n    <name>path</name>\n    <LineString>\n      <altitudeMode>" + mode +
         "</altitudeMode>\n      <coordinates>";
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    const GeoWaypoint& w = m.waypoints[i];
    out += (i ? " " : "") + kmlCoordinate(w.ll.lon_deg, w.ll.lat_deg, alt(w));
  }
  out += "</coordinates>\n    </LineString>\n  </Placemark>\n";
  out += "  <Folder>\n    <name>waypoints</name>\n";
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    const GeoWaypoint& w = m.waypoints[i];
    out += "    <Placemark><name>" + std::to_string(i) + "</name><Point><altitudeMode>" + mode +
           "</altitudeMode><coordinates>" + kmlCoordinate(w.ll.lon_deg, w.ll.lat_deg, alt(w)) +
           "</coordinates></Point></Placemark>\n";
  }
  out += "  </Folder>\n  <Folder>\n    <name>zones</name>\n";
  for (const GeoZone& z : m.zones) {
    out += "    <Placemark><name>" + xmlEscaped(z.name) + "</name><description>" +
           (z.kind == ZoneKind::Inclusion ? "inclusion" : "exclusion") + "; " + bandText(m, z) +
           "</description><Polygon><altitudeMode>clampToGround</altitudeMode><outerBoundaryIs><LinearRing>"
           "<coordinates>";
    const std::vector<LonLat> ring = geo_detail::closedCounterClockwise(z.ring);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      out += (i ? " " : "") + kmlCoordinate(ring[i].lon_deg, ring[i].lat_deg, 0.0);
    }
    out += "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
  }
  out += "  </Folder>\n</Document>\n</kml>\n";
  return out;
}

}  // namespace torrt
