#pragma once
// Point-cloud analysis, the paper's Algorithm 3: surface density, density class, spacing
// statistics, and the planning parameters derived from them (StepSize = SA(spacing), the C-space
// = CSA(map)). The definitions of SA and CSA are ours: see docs/analysis.md.
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace torrt {

/// The paper's density classes [pts/m^2].
enum class DensityClass { TooSparse, Sparse, Low, Medium, High, ExtremelyDense };
std::string toString(DensityClass c);
DensityClass classifyDensity(double density_ptsm2, double lower_bound_ptsm2);

struct AnalysisOptions {
  double sample_fraction = 0.01;          ///< the paper's 1 % subsample
  std::size_t min_samples = 2000;         ///< at least this many (or all points, if fewer)
  int k_neighbours = 8;                   ///< FINDNN: k
  double density_radius_m = 2.0;          ///< FINDNR: r; density = mean count / (pi r^2)
  double min_density_ptsm2 = 0.25;        ///< FAIL below this (documented lower bound)
  double safe_ratio = 0.6;                ///< S = ratio * StepSize (eq. 1 allows 0.5 .. 0.8)
  std::optional<double> step_size_m;      ///< override SA
  std::optional<double> safe_distance_m;  ///< override S (metres)
  std::optional<double> ceiling_m;        ///< override the C-space top (absolute altitude, file frame)
  /// Override the C-space box (file frame); --ceiling, if given, still sets its top. Unless
  /// bounds_known_space, x and y must lie within the map's footprint (boundsProblem).
  std::optional<Aabb> bounds_m;
  bool bounds_known_space = false;  ///< the box is known space (a .3dmap's declared grid)
  MapKind map_kind = MapKind::Airborne;
  std::uint64_t seed = 1;  ///< subsample seed
  /// The file's coordinate resolution at its largest coordinate (RawCloud::coordinate_step_m; 0 =
  /// exact): above kPrecisionErrorFraction x S the map is unusable, above kPrecisionWarningFraction
  /// x S a warning is recorded.
  double coordinate_step_m = 0.0;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

struct SpacingStats {  ///< nearest-neighbour distances of the samples [m]
  double min_m = 0, median_m = 0, mean_m = 0, p90_m = 0, p99_m = 0, max_m = 0;
};

/// Lost float precision, as fractions of S: the file may place a point up to sqrt(3)/2 steps from
/// where the scanner saw it, so a step above S/4 eats into the margin (an error: the map is
/// unusable), and one above S/100 is worth knowing (a warning: float32 UTM files with 0.5 m steps
/// and S = 3 m still plan).
inline constexpr double kPrecisionErrorFraction = 0.25;
inline constexpr double kPrecisionWarningFraction = 0.01;
/// A map of two or more points whose largest extent is below this [m] is implausible (a wrong
/// byte order or unit): an error.
inline constexpr double kMinPlausibleExtentM = 1e-3;

struct MapAnalysis {
  bool ok = false;                    ///< false: density below the lower bound (FAIL)
  std::string failure;                ///< why, when !ok
  std::vector<std::string> warnings;  ///< what holds but is worth knowing (lost float precision)
  std::size_t points = 0;
  std::size_t samples = 0;
  double density_ptsm2 = 0.0;  ///< mean surface density
  double density_std_ptsm2 = 0.0;
  double bbox_density_ptsm2 = 0.0;  ///< points / footprint area, for comparison
  DensityClass density_class = DensityClass::TooSparse;
  SpacingStats spacing;
  double step_size_m = 0.0;              ///< SA(spacing) or the override
  double safe_distance_m = 0.0;          ///< S
  double ground_z_m = 0.0;               ///< robust lowest surface (local frame)
  double top_z_m = 0.0;                  ///< robust highest structure (local frame)
  Aabb cspace;                           ///< CSA(map), local frame
  MapKind map_kind = MapKind::Airborne;  ///< the kind the analysis assumed (AnalysisOptions::map_kind)
  double analysis_time_s = 0.0;
  std::uint64_t seed = 0;
};

/// Why `bounds_m` (file frame) cannot be the C-space of `map`, or "" if it can: outside the
/// scanned footprint a point cloud says nothing (unknown, not free), so the box may not extend
/// past the points' x-y extent (unless known_space); the ceiling may rise freely. `flag` names
/// the option in the message.
std::string boundsProblem(const PointCloudMap& map, const Aabb& bounds_m, bool known_space, const std::string& flag);

/// The first of the options' StepSize, S and ceiling that makes no sense for `map`: a StepSize
/// longer than the map's diagonal, an S of more than half of it, a ceiling more than 1000 m above
/// the highest point. `what` follows the field's name and value in a message ("m is larger
/// than the map (diagonal 1393 m)"); field None and `what` empty if all three are fine.
struct MapRelativeProblem {
  enum class Field { None, StepSize, SafeDistance, Ceiling };
  Field field = Field::None;
  std::string what;
};
MapRelativeProblem mapRelativeProblem(const PointCloudMap& map, const AnalysisOptions& options);

/// Runs Algorithm 3. Never throws for a sparse map: returns ok = false with the reason.
MapAnalysis analyzeMap(const PointCloudMap& map, const AnalysisOptions& options);

}  // namespace torrt
