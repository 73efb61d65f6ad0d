#pragma once
// Helpers shared by the mission writers: deterministic numbers, ring orientation, altitudes.
#include "torrt/geo/mission.hpp"

#include <string>
#include <vector>

namespace torrt::geo_detail {

constexpr int kDegreeDecimals = 9;  // 1e-9 deg < 0.12 mm
constexpr int kMetreDecimals = 3;   // 1 mm

/// v with exactly `decimals` decimals, '.' as separator whatever the locale; "-0.000" is "0.000".
std::string fixed(double v, int decimals);
/// v rounded to `decimals` decimals, as a double (for JSON writers that print the shortest form).
double rounded(double v, int decimals);

/// s with every byte sequence that is not UTF-8 replaced by U+FFFD (names may come from file names).
std::string validUtf8(const std::string& s);

/// The ring closed (last == first) and counter-clockwise in the lon/lat plane (RFC 7946 exterior).
std::vector<LonLat> closedCounterClockwise(const std::vector<LonLat>& ring);

/// The altitude of a waypoint in the mission's altitude frame.
double missionAltitude(const GeoMission& m, const GeoWaypoint& w);
/// "relative to home" or "above mean sea level (EGM96)".
std::string altitudeFrameName(AltitudeFrame frame);
/// A zone band bound [m]: map height -> relative to home; infinities stay infinite.
double bandRelativeToHome(const GeoMission& m, double map_height_m);

}  // namespace torrt::geo_detail
