#pragma once
// torrt_bench's comparisons, one file each: Warframe (warframe.cpp), map representations
// (backends.cpp), planners with the optional anytime comparison (planners.cpp, anytime.cpp).
// Each mode parses its own flags, runs, adds its files to `outputs` and its results to `root`
// (results.json), commits and returns the exit code.
#include "bench/bench_common.hpp"

namespace torrt::bench {

/// --warframe DIR: the Warframe voxel benchmark.
int warframeMode(BenchRun& run);

/// The map both map modes share: loaded, analysed, and the checker options of the analysis.
struct BenchMap {
  MapPtr map;
  CheckerOptions options;
  double load_s = 0, memory_mb = 0;
};

/// Options of the map modes, parsed (and rejected) before the map is loaded.
struct MapModeOptions {
  BenchContext ctx;
  MapKind kind = MapKind::Airborne;
  std::size_t queries = 20, runs_per_query = 1;
  double min_query_distance_m = 100, grid_cell_m = 2.5, ceiling_above_ground_m = 14;
  std::string set = "both";
  std::string planners = "all";
  std::string planning_checker = "kdtree";
  double planning_cell_m = 0;
  std::optional<double> anytime_s;
  std::vector<double> octree_resolutions, grid_cells;
};
MapModeOptions parseMapModeOptions(const cli::Args& args, std::uint64_t seed);

/// --compare-backends: kd-tree vs OctoMap vs distance grid vs the nearest-point rule.
int backendsMode(BenchRun& run, const MapModeOptions& options, const BenchMap& map);

/// The planner comparison (and with --anytime the anytime one) on the open and low query sets.
int plannersMode(BenchRun& run, const MapModeOptions& options, const BenchMap& map);

}  // namespace torrt::bench
