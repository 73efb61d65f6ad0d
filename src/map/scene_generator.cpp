#include "torrt/map/scene_generator.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <cmath>

namespace torrt {

void CampusOptions::validate() const {
  if (!(ground_spacing_m >= 0.1 && ground_spacing_m <= 10.0))
    throw InvalidArgument("ground_spacing_m: " + std::to_string(ground_spacing_m) + " must be in [0.1, 10]");
  if (!(wall_spacing_m >= 0.1 && wall_spacing_m <= 10.0))
    throw InvalidArgument("wall_spacing_m: " + std::to_string(wall_spacing_m) + " must be in [0.1, 10]");
  if (!(noise_m >= 0.0 && noise_m <= 1.0))
    throw InvalidArgument("noise_m: " + std::to_string(noise_m) + " must be in [0, 1]");
}

const std::vector<Building>& campusBuildings() {
  // Placed so that the paper's three test cases each have something in the way.
  static const std::vector<Building> b = {
      {170, 60, 210, 100, 40},   // blocks preset 1 (the straight line passes over its middle)
      {110, 180, 140, 215, 45},  // blocks preset 2
      {160, 160, 175, 175, 30},  // a pavilion in the way of preset 3
      {20, 20, 70, 60, 18},     {20, 90, 60, 150, 25},  {210, 180, 260, 250, 50},  // the tallest block
      {80, 60, 110, 110, 12},   {190, 10, 240, 40, 22}, {30, 230, 80, 262, 30},   {150, 225, 190, 260, 15},
  };
  return b;
}

const std::vector<PresetQuery>& campusPresets() {
  // The paper's cases, z lowered by 75 m to the campus' ground level (its campus map is absolute).
  static const std::vector<PresetQuery> q = {
      {1, {230, 120, 45}, {150, 30, 15}, "target orientation: (230,120,120) -> (150,30,90) in the paper"},
      {2, {230, 120, 45}, {90, 225, 20}, "up-sample optimisation: (230,120,120) -> (90,225,95) in the paper"},
      {3, {158, 150, 21}, {175, 185, 25}, "B-spline optimisation: (158,150,96) -> (175,185,100) in the paper"},
  };
  return q;
}

namespace {
constexpr double kSize = 270.0;

bool inFootprint(double x, double y) {
  for (const auto& b : campusBuildings())
    if (x > b.x0 && x < b.x1 && y > b.y0 && y < b.y1) return true;
  return false;
}

struct Tree {
  double x, y, trunk_h, crown_r;
};

std::vector<Tree> trees() {
  std::vector<Tree> t;
  for (double x = 72; x <= 160; x += 11) t.push_back({x, 128, 5.0 + std::fmod(x, 3.0), 3.5 + std::fmod(x, 2.0)});
  for (double y = 160; y <= 250; y += 12) t.push_back({95, y, 4.5 + std::fmod(y, 2.5), 3.0 + std::fmod(y, 1.5)});
  for (double x = 215; x <= 262; x += 10) t.push_back({x, 150, 6.0, 4.0});
  return t;
}
}  // namespace

std::vector<Vec3f> generateCampus(const CampusOptions& opt) {
  opt.validate();
  Rng rng(opt.seed);
  std::vector<Vec3f> pts;
  pts.reserve(420000);
  auto add = [&](double x, double y, double z) {
    // One draw per statement, z first: C++ leaves the order of evaluation of function arguments
    // open, and the campus must be the same under every compiler (test_regression pins it).
    const double nz = rng.normal();
    const double ny = rng.normal();
    const double nx = rng.normal();
    pts.emplace_back(static_cast<float>(x + opt.noise_m * nx), static_cast<float>(y + opt.noise_m * ny),
                     static_cast<float>(z + opt.noise_m * nz));
  };
  const double g = opt.ground_spacing_m;
  // Ground: a jittered grid with gentle relief (a slope and a wave), not under buildings.
  auto ground = [](double x, double y) { return 0.004 * x + 0.6 * std::sin(x / 40.0) * std::cos(y / 55.0); };
  for (double y = 0; y <= kSize; y += g)
    for (double x = 0; x <= kSize; x += g) {
      const double jx = std::min(kSize, std::max(0.0, x + (rng.uniform() - 0.5) * g * 0.5));
      const double jy = std::min(kSize, std::max(0.0, y + (rng.uniform() - 0.5) * g * 0.5));
      if (inFootprint(jx, jy)) continue;
      add(jx, jy, ground(jx, jy));
    }
  const double w = opt.wall_spacing_m;
  for (const auto& b : campusBuildings()) {
    const double base = ground(0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1));
    const double top = base + b.height_m;
    // Flat roof with a parapet-free edge, plus a small rooftop plant room on large roofs.
    for (double y = b.y0; y <= b.y1; y += g)
      for (double x = b.x0; x <= b.x1; x += g) {
        const bool plant =
            (b.x1 - b.x0) > 35 && std::abs(x - 0.5 * (b.x0 + b.x1)) < 5 && std::abs(y - 0.5 * (b.y0 + b.y1)) < 5;
        add(x, y, top + (plant ? 2.0 : 0.0));
      }
    // Four walls.
    for (double z = base; z <= top; z += w) {
      for (double x = b.x0; x <= b.x1; x += w) {
        add(x, b.y0, z);
        add(x, b.y1, z);
      }
      for (double y = b.y0; y <= b.y1; y += w) {
        add(b.x0, y, z);
        add(b.x1, y, z);
      }
    }
  }
  // Trees: a trunk and a spherical crown sampled on its surface (upper hemisphere denser, as a
  // scanner from above sees it).
  for (const auto& t : trees()) {
    const double base = ground(t.x, t.y);
    for (double z = 0; z < t.trunk_h; z += 0.4)
      for (int k = 0; k < 6; ++k) add(t.x + 0.25 * std::cos(k), t.y + 0.25 * std::sin(k), base + z);
    const double cz = base + t.trunk_h + t.crown_r * 0.8;
    const int n = static_cast<int>(4.0 * M_PI * t.crown_r * t.crown_r * 2.5);
    for (int i = 0; i < n; ++i) {
      const double u = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * M_PI);
      const double s = std::sqrt(1.0 - u * u);
      add(t.x + t.crown_r * s * std::cos(phi), t.y + t.crown_r * s * std::sin(phi), cz + t.crown_r * u);
    }
  }
  return pts;
}

}  // namespace torrt
