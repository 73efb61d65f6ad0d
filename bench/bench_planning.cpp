// Core benchmark: map load + index, analysis, and per-query planning time on the real
// AHN3 Delft and Toronto maps, open and low-altitude query sets. Prints a table; not a test.
//   build: cmake -DTORRT_BUILD_BENCHMARKS=ON ... && make bench_planning
//   run:   bench_planning [DATA_DIR]   (default $TORRT_DATA_DIR or ../shared/maps)
#include "torrt/collision/checker_options.hpp"
#include "torrt/core/stats.hpp"
#include "torrt/torrt.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace torrt;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double pct(const std::vector<double>& v, double q) { return nearestRankQuantile(v, q); }

void runSet(const char* name, const MapPtr& map, const MapAnalysis& an, double ceiling_local, int n_queries,
            MapKind kind, RrtAlgorithm algorithm) {
  CheckerOptions co = checkerOptions(an);  // S = 3 m (the analysis' override)
  co.map_kind = kind;
  if (std::isfinite(ceiling_local)) co.cspace.max_m.z() = ceiling_local;
  auto checker = makeKdTreeChecker(map, co);
  auto t0 = Clock::now();
  const auto queries = feasibleQueries(*checker, static_cast<std::size_t>(n_queries), 100.0, 2.5, 42);
  const double qgen = since(t0);
  std::vector<double> times, queries_made, lengths;
  int solved = 0, total = 0;
  for (const auto& q : queries) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RrtOptions ro = withAlgorithm({}, algorithm);
      ro.step_size_m = 5.0;
      ro.seed = seed;
      ro.max_time_s = 2.0;
      TargetRrt rrt(checker, ro);
      const PlanResult r = rrt.solve(q.start, q.goal);
      ++total;
      if (!r.solved()) continue;
      ++solved;
      times.push_back(r.planning_time_s * 1e3);
      queries_made.push_back(double(r.collision_queries));
      lengths.push_back(r.length_m / q.reference_length_m);
    }
  }
  std::printf(
      "  %-22s %-8s %-13s %3zu queries x 5 seeds (generated in %.1f s): solved %d/%d, time median %.2f ms p90 %.2f ms, "
      "collision queries median %.0f p90 %.0f, length/grid-ref median %.2f\n",
      name, toString(kind).c_str(), toString(algorithm).c_str(), queries.size(), qgen, solved, total, pct(times, 0.5),
      pct(times, 0.9), pct(queries_made, 0.5), pct(queries_made, 0.9), pct(lengths, 0.5));
}
}  // namespace

int main(int argc, char** argv) {
  std::string dir =
      argc > 1 ? argv[1] : (std::getenv("TORRT_DATA_DIR") ? std::getenv("TORRT_DATA_DIR") : TORRT_DATA_DIR_DEFAULT);
  for (const char* file : {"ahn3_delft_merged.ply", "TO_core_last_zoom.ply"}) {
    const std::string path = (std::filesystem::path(dir) / file).string();
    if (!std::filesystem::exists(path)) {
      std::printf("%s: not found, skipped\n", path.c_str());
      continue;
    }
    std::vector<double> load;
    MapPtr map;
    for (int rep = 0; rep < 3; ++rep) {
      map.reset();  // freeing the previous copy is not part of loading
      auto t0 = Clock::now();
      map = loadMap(path);
      load.push_back(since(t0));
    }
    AnalysisOptions ao;
    ao.safe_distance_m = 3.0;
    ao.step_size_m = 5.0;
    auto t0 = Clock::now();
    const MapAnalysis an = analyzeMap(*map, ao);
    const double ta = since(t0);
    std::printf("%s: %zu points, load+clean+index median %.3f s (3 runs), analysis %.3f s\n", file, map->size(),
                pct(load, 0.5), ta);
    for (const MapKind kind : {MapKind::Airborne, MapKind::Full3d})
      for (const RrtAlgorithm a : {RrtAlgorithm::OneTree, RrtAlgorithm::Bidirectional, RrtAlgorithm::Auto}) {
        if (std::getenv("TORRT_BENCH_LOW_ONLY") == nullptr)
          runSet("open", map, an, std::numeric_limits<double>::infinity(), 20, kind, a);
        runSet("low altitude (+14 m)", map, an, map->bounds().min_m.z() + 14.0, 20, kind, a);
      }
  }
  return 0;
}
