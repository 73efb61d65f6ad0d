#pragma once
// The embedded default map: a deterministic, campus-like airborne scene generated in code
// (ground, buildings of several heights with roofs and walls, rows of trees), about
// 270 x 270 x 52 m and ~400k points, like the paper's UCSD campus map. Same options -> same points
// on every platform (torrt::Rng).
#include "torrt/core/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace torrt {

struct CampusOptions {
  std::uint64_t seed = 2020;       ///< jitter / noise seed
  double ground_spacing_m = 0.55;  ///< grid spacing of ground and roof samples (~3.3 pts/m^2)
  double wall_spacing_m = 0.7;     ///< spacing of wall samples (~2 pts/m^2)
  double noise_m = 0.03;           ///< Gaussian range noise (std) on every point
  void validate() const;
};

/// Axis-aligned building footprint and roof height (local frame, ground at z = 0).
struct Building {
  double x0, y0, x1, y1, height_m;
};

/// The buildings of the default campus (for tests and documentation).
const std::vector<Building>& campusBuildings();

/// Generates the campus points (local frame: x, y in [0, 270], ground at z = 0).
std::vector<Vec3f> generateCampus(const CampusOptions& options = {});

/// The paper's three test cases (slide "Simulation"), adapted to the campus: start, goal, and
/// what each shows. Preset ids are 1, 2, 3.
struct PresetQuery {
  int id;
  Vec3 start;
  Vec3 goal;
  std::string shows;
};
const std::vector<PresetQuery>& campusPresets();

/// Name used for the embedded map in outputs.
inline const char* kDefaultMapName = "embedded:campus";

}  // namespace torrt
