#pragma once
// The binary side of scene.html: map decimation and the compact base64 arrays the page decodes.
#include "torrt/core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace torrt::scene_html {

/// Decimated map points with the cell size that produced them (the typical point spacing [m],
/// which sets the on-screen point size).
struct DecimatedCloud {
  std::vector<Vec3f> points_m;
  double spacing_m = 1.0;
};

/// See decimateScenePoints (scene_html.hpp).
DecimatedCloud decimate(const std::vector<Vec3f>& points, std::size_t max_points);

/// The points' bounding box, from float minima and maxima (exact, and no conversion per point).
Aabb boundsOf(const std::vector<Vec3f>& points);

/// Standard base64 (RFC 4648, with '=' padding) of raw bytes.
std::string base64(const std::vector<std::uint8_t>& bytes);

/// Appends v as 4 little-endian bytes of an IEEE float32.
void appendFloat32(std::vector<std::uint8_t>& out, double v);

/// Map points quantised to int16 per axis: p = lo + (q + 32768) * step.
struct QuantisedCloud {
  Vec3 lo_m = Vec3::Zero();
  Vec3 step_m = Vec3::Ones();
  std::string base64_xyz;  ///< x, y, z int16 little-endian per point
};

/// Quantises points - origin over their bounding box (an empty cloud gives an empty string).
QuantisedCloud quantise(const std::vector<Vec3f>& points, const Vec3& origin_m);

}  // namespace torrt::scene_html
