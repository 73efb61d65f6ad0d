#pragma once
// Small generated scenes for the scene.html tests.
#include "torrt/io/scene_html.hpp"

#include <cstdint>

namespace torrt::test {

/// A 60 m x 40 m ground grid (0.5 m spacing) with a 10 m x 10 m x 15 m box at the centre, and a
/// red path from one corner over the box to the other, with start and goal.
inline SceneHtml boxScene() {
  SceneHtml s;
  s.title = "box scene";
  for (double x = -30.0; x <= 30.0; x += 0.5)
    for (double y = -20.0; y <= 20.0; y += 0.5) s.map_points_m.emplace_back(float(x), float(y), 0.0f);
  for (double a = -5.0; a <= 5.0; a += 0.5)
    for (double z = 0.0; z <= 15.0; z += 0.5) {
      s.map_points_m.emplace_back(float(a), -5.0f, float(z));
      s.map_points_m.emplace_back(float(a), 5.0f, float(z));
      s.map_points_m.emplace_back(-5.0f, float(a), float(z));
      s.map_points_m.emplace_back(5.0f, float(a), float(z));
    }
  SceneHtmlPolyline path;
  path.name = "RRT path";
  path.points_m = {Vec3(-25, -15, 3), Vec3(-8, -6, 19), Vec3(8, 6, 19), Vec3(25, 15, 3)};
  s.polylines.push_back(path);
  s.start_m = path.points_m.front();
  s.goal_m = path.points_m.back();
  s.stats = {{"path length [m]", "68.4"}, {"seed", "1"}};
  return s;
}

/// boxScene with a keep-out zone and a flight along the path (value: distance from the path).
inline SceneHtml fullScene() {
  SceneHtml s = boxScene();
  SceneHtmlZone zone;
  zone.name = "no-fly";
  zone.polygon_m = {Eigen::Vector2d(12, -18), Eigen::Vector2d(28, -18), Eigen::Vector2d(28, -4),
                    Eigen::Vector2d(12, -4)};
  zone.z_min_m = 0.0;
  zone.z_max_m = 25.0;
  s.zones.push_back(zone);
  SceneHtmlFlight f;
  f.name = "flight";
  const Path& p = s.polylines.front().points_m;
  for (int i = 0; i <= 300; ++i) {
    const double u = 3.0 * i / 300.0;
    const auto k = std::min<std::size_t>(static_cast<std::size_t>(u), 2);
    const double w = u - static_cast<double>(k);
    f.t_s.push_back(0.1 * i);
    f.position_m.push_back((1.0 - w) * p[k] + w * p[k + 1] + Vec3(0.0, 0.0, 1.0 + 0.5 * w));
    f.value.push_back(1.0 + 0.5 * w);
  }
  s.flights.push_back(f);
  return s;
}

/// A deterministic pseudo-random value in [0, 1) (splitmix64 of i).
inline double hashUnit(std::uint64_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

}  // namespace torrt::test
