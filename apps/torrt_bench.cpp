// torrt_bench: planner, map-representation and Warframe comparisons. See docs/bench.md.
// Thin: parse, call the library (and OMPL through torrt_ompl), write results.csv / results.json /
// SVG charts. The comparisons live in apps/bench/, one file each.
#include "bench/modes.hpp"
#include "bench/planner_runs.hpp"

#include "common/cli.hpp"
#include "common/map_flags.hpp"
#include "common/outputs.hpp"

#include "torrt/collision/checker_options.hpp"
#include "torrt/io/report_json.hpp"
#include "torrt/torrt.hpp"

#if TORRT_HAVE_OMPL
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

#include <iostream>

using namespace torrt;
using namespace torrt::bench;
using namespace torrt::cli;

namespace {

const char* kUsage =
    "usage: torrt_bench --map FILE [options]          planner comparison (torrt vs OMPL) on one map\n"
    "       torrt_bench --map FILE --compare-backends  kd-tree vs OctoMap vs the plain nearest-point rule\n"
    "       torrt_bench --warframe DIR [--problems N]  Warframe voxel benchmark (known optimal lengths)\n"
    "Writes DIR/results.csv, results.json and SVG charts (see docs/bench.md).\n\noptions:\n";

std::vector<FlagSpec> flags() {
  return {
      {"map", "FILE", "map file (.ply .pcd .xyz .txt .csv .3dmap .las) or directory; repeat for tiles", true},
      {"map-kind", "KIND", "airborne (default) or full3d"},
      {"queries", "N", "queries per set, feasibleQueries with ends >= 100 m apart (default 20)"},
      {"runs-per-query", "N", "runs of every planner on every query (torrt seeds seed + q + 1000 r; default 1)"},
      {"min-query-distance", "M", "minimum start-goal distance [m] (default 100)"},
      {"seed", "N", "query-set, planner and smoothing seed; OMPL's global seed (default 1)"},
      {"set", "NAME", "open | low | both (default both)"},
      {"ceiling-above-ground", "M", "low-altitude set: C-space top this far above the lowest point (default 14)"},
      {"max-time", "S", "per-query planning budget [s] (default 2)"},
      {"planners", "LIST",
       "comma list: all | torrt | ompl | a family (RRT, RRTConnect, RRTstar, InformedRRTstar, "
       "BITstar) | an id such as RRTConnect/users (default all)"},
      {"smooth", "", "shortcut-smooth every certified path (SmootherKind::Shortcut, same checker)"},
      {"shortcut-margin", "M",
       "with --smooth: extra clearance the shortcuts keep beyond S [m] (default: the smoother's, 0.25 S)"},
      {"smooth-passes", "N",
       "with --smooth: shortcut passes, each on the last one's waypoints, while one shortens by > 0.1 % (default 3, "
       "the smoother's)"},
      {"step-size", "M", "torrt StepSize [m] (default 5, the paper's)"},
      {"safe-dist", "M", "safe distance S [m] (default 3, the paper's)"},
      {"resolution", "F",
       "OMPL 'as users do' state validity checking resolution, fraction of the extent (default 0.01)"},
      {"grid-cell", "M", "lattice cell of the feasibility proof of each query [m] (default 2.5)"},
      {"anytime", "S", "also run the anytime comparison with this budget per query [s]"},
      {"planning-checker", "KIND",
       "what torrt and OMPL/ours plan with: kdtree (default), grid or octomap; queries and "
       "re-verification always use the kd-tree checker"},
      {"planning-cell", "M", "cell (grid, default S/6) or leaf size (octomap, default 0.25) of --planning-checker [m]"},
      {"compare-backends", "", "map-representation comparison instead of planning"},
      {"octree-resolutions", "LIST", "OctoMap leaf sizes for --compare-backends [m] (default 0.1,0.25,0.5)"},
      {"grid-cells", "LIST", "distance-grid cell sizes for --compare-backends [m] (default 1,0.5)"},
      {"backend-points", "N", "random points for --compare-backends agreement and timing (default 1000)"},
      {"warframe", "DIR", "Warframe folder with *.3dmap and *.3dmap.3dscen"},
      {"problems", "N", "Warframe problems per map, a seeded sample (default 50)"},
      {"warframe-safe-dist", "V", "Warframe safe distance in voxels, in [0.867, 1) (default 0.9)"},
      {"warframe-step", "V", "Warframe StepSize in voxels (default: from the analysis, S / 0.6, as torrt_plan)"},
      {"warframe-time", "S", "Warframe budget per problem [s] (default 1)"},
      {"warframe-optimize", "S", "Warframe: torrt_plan's --optimize-time per problem [s] (default 1; 0 = off)"},
      {"warframe-algorithm", "NAME", "Warframe: torrt_plan's --algorithm (default auto)"},
      {"out", "DIR", "output directory (default bench_out)"},
      {"quiet", "", "no progress bar and no summary on stdout"},
      {"help", "", "this text"},
  };
}

std::vector<double> positiveList(const Args& args, const std::string& flag, const std::string& def) {
  std::vector<double> out;
  for (const auto& t : splitList(args.str(flag, def))) {
    const double r = parseNumber(flag, t);
    if (!(r > 0)) throw UsageError("--" + flag + ": '" + t + "' must be > 0");
    out.push_back(r);
  }
  return out;
}

}  // namespace

namespace torrt::bench {

MapModeOptions parseMapModeOptions(const Args& args, std::uint64_t seed) {
  MapModeOptions o;
  o.kind = parseMapKind(args.str("map-kind", "airborne"), "--map-kind");
  BenchContext& ctx = o.ctx;
  ctx.step_size_m = positiveFlag(args, "step-size", 5.0);
  ctx.safe_distance_m = positiveFlag(args, "safe-dist", 3.0);
  ctx.max_time_s = positiveFlag(args, "max-time", 2.0);
  ctx.resolution = args.num("resolution", 0.01);
  if (!(ctx.resolution > 0 && ctx.resolution <= 1))
    throw UsageError("--resolution: '" + args.str("resolution") + "' must be in (0, 1]");
  ctx.smooth = args.has("smooth");
  ctx.shortcut_margin_m = args.optNum("shortcut-margin");
  if (ctx.shortcut_margin_m && *ctx.shortcut_margin_m < 0)
    throw UsageError("--shortcut-margin: '" + args.str("shortcut-margin") + "' must be >= 0");
  const std::uint64_t passes = args.u64("smooth-passes", 3);
  if (passes < 1 || passes > 100)
    throw UsageError("--smooth-passes: '" + args.str("smooth-passes") + "' must be in [1, 100]");
  ctx.smooth_passes = static_cast<int>(passes);
  ctx.seed = seed;
  o.queries = static_cast<std::size_t>(args.u64("queries", 20));
  if (o.queries == 0) throw UsageError("--queries: must be >= 1");
  o.runs_per_query = static_cast<std::size_t>(args.u64("runs-per-query", 1));
  if (o.runs_per_query == 0 || o.runs_per_query > 1000)
    throw UsageError("--runs-per-query: '" + args.str("runs-per-query") + "' must be in [1, 1000]");
  o.min_query_distance_m = positiveFlag(args, "min-query-distance", 100.0);
  o.grid_cell_m = positiveFlag(args, "grid-cell", 2.5);
  o.ceiling_above_ground_m = positiveFlag(args, "ceiling-above-ground", 14.0);
  o.set = lower(args.str("set", "both"));
  if (o.set != "open" && o.set != "low" && o.set != "both")
    throw UsageError("--set: '" + args.str("set") + "' is not open, low or both");
  o.planners = args.str("planners", "all");
  selectPlanners(o.planners);  // rejects an unknown planner before the map is loaded
  o.planning_checker = lower(args.str("planning-checker", "kdtree"));
  if (o.planning_checker != "kdtree" && o.planning_checker != "grid" && o.planning_checker != "octomap")
    throw UsageError("--planning-checker: '" + args.str("planning-checker") + "' is not kdtree, grid or octomap");
  o.planning_cell_m = args.num("planning-cell", 0.0);
  if (!(o.planning_cell_m >= 0)) throw UsageError("--planning-cell: '" + args.str("planning-cell") + "' must be >= 0");
  o.anytime_s = args.optNum("anytime");
  if (o.anytime_s && !(*o.anytime_s > 0)) throw UsageError("--anytime: '" + args.str("anytime") + "' must be > 0");
  o.octree_resolutions = positiveList(args, "octree-resolutions", "0.1,0.25,0.5");
  o.grid_cells = positiveList(args, "grid-cells", "1,0.5");
  return o;
}

}  // namespace torrt::bench

namespace {

int run(int argc, char** argv) {
  // The map flags but --crop-margin: the queries span the whole C-space, there is no corridor.
  std::vector<FlagSpec> specs = flags(), map_specs = mapReadFlags(false);
  specs.insert(specs.begin() + 1, map_specs.begin(), map_specs.end());
  Args args("torrt_bench", specs);
  args.parse(argc, argv);
  if (args.has("help")) {
    std::cout << helpText(kUsage, args);
    return kExitOk;
  }
  const bool quiet = args.has("quiet");
  const std::uint64_t seed = args.u64("seed", 1);
#if TORRT_HAVE_OMPL
  // OMPL's seed is process-global: set once, before any OMPL object exists (docs/bench.md).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
#endif
  OutputSet outputs(args.str("out", "bench_out"));
  Json root = Json::object();
  root.set("torrt_bench", "0.1.0");
  root.set("arguments", givenJson(args));
  root.set("seed", seed);
  BenchRun bench{args, seed, quiet, outputs, root};
  if (args.has("warframe")) {
    rejectMapReadFlags(args, "applies to --map, not --warframe");
    return warframeMode(bench);
  }

  if (!args.has("map")) throw UsageError("--map FILE (or --warframe DIR) is required; see --help");
  MapModeOptions options = parseMapModeOptions(args, seed);
  BenchContext& ctx = options.ctx;
  const MapReadOptions read_options = parseMapReadOptions(args, {}, false);

  // ---- map, analysis (C-space), the common checker options
  BenchMap bm;
  const double rss0 = residentBytes();
  const auto t0 = Clock::now();
  RawCloud file_info;
  bm.map = ctx.map = withOrigin(args, "map", [&] { return loadMap(mapPaths(args), {}, read_options, &file_info); });
  bm.load_s = since(t0);
  bm.memory_mb = (residentBytes() - rss0) / 1e6;
  AnalysisOptions ao;
  ao.map_kind = options.kind;
  ao.seed = seed;
  ao.step_size_m = ctx.step_size_m;
  ao.safe_distance_m = ctx.safe_distance_m;
  MapAnalysis an = analyzeMap(*ctx.map, ao);
  if (!an.ok) {
    std::cerr << "torrt_bench: error: map " << ctx.map->source() << " is unusable: " << an.failure << "\n";
    return kExitMapUnusable;
  }
  // With --crop the queries and the planners keep to the crop's planning box (S plus one height
  // cell inside it), where the cropped map is the whole file's.
  const std::optional<Json> crop_json = restrictToCrop(an, *ctx.map, read_options, {});
  bm.options = checkerOptions(an);
  Json jmap = Json::object();
  jmap.set("source", ctx.map->source()).set("points", ctx.map->size()).set("kind", toString(options.kind));
  jmap.set("load_s", bm.load_s).set("step_size_m", ctx.step_size_m).set("safe_distance_m", ctx.safe_distance_m);
  setMapFrame(jmap, &file_info);
  if (crop_json) jmap.set("crop", *crop_json);
  root.set("map", jmap);
  if (!quiet)
    std::cout << ctx.map->source() << ": " << ctx.map->size() << " points, loaded in " << fmt(bm.load_s, 3)
              << " s; S = " << ctx.safe_distance_m << " m, StepSize = " << ctx.step_size_m << " m\n";

  if (args.has("compare-backends")) return backendsMode(bench, options, bm);
  return plannersMode(bench, options, bm);
}

}  // namespace

int main(int argc, char** argv) { return runMain("torrt_bench", run, argc, argv); }
