// torrt_plan: map -> analysis -> certified target-oriented RRT -> path files.
// Thin: parse, call the library, write. See README "torrt_plan" for flags, outputs, exit codes.
#include "common/cli.hpp"
#include "common/map_flags.hpp"
#include "common/outputs.hpp"
#include "common/pages.hpp"
#include "common/report.hpp"
#include "plan/mission_outputs.hpp"
#include "plan/mission_route.hpp"
#include "torrt/analysis/path_clearance.hpp"
#include "torrt/io/report_json.hpp"

#include "torrt/collision/checker_options.hpp"
#include "torrt/collision/coverage.hpp"

#include "torrt/io/trajectory_csv.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/torrt.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <optional>
#include <cstdio>
#include <iostream>

using namespace torrt;
using namespace torrt::cli;

namespace {

const char* kUsage =
    "usage: torrt_plan [--map FILE] --start X,Y,Z --goal X,Y,Z [options]\n"
    "       torrt_plan --preset 1|2|3 [options]          (the embedded campus map)\n"
    "       torrt_plan [--map FILE] --analyze-only [options]\n"
    "Plans a collision-free path on a point-cloud map (PLY, PCD, LAS, XYZ/TXT/CSV, .3dmap).\n"
    "Without --map the embedded campus map is used. Coordinates are in the map file's frame.\n\n"
    "options:\n";

std::vector<FlagSpec> flags() {
  return {
      {"map", "FILE",
       "map file (.ply .pcd .xyz .txt .csv .3dmap .las) or directory; repeat for tiles; default: embedded campus",
       true},
      {"start", "X,Y,Z", "start position [m]"},
      {"goal", "X,Y,Z", "goal position [m]"},
      {"preset", "N", "the paper's test case N = 1, 2, 3 on the embedded map"},
      {"goal-bias", "P", "p_g, probability of sampling the goal, in [0, 1] (default 0.1)"},
      {"step-size", "M", "RRT StepSize [m] (default: from the map analysis)"},
      {"safe-dist", "M", "safe distance S [m] (default: 0.6 x StepSize)"},
      {"safe-ratio", "R", "S = R x StepSize when --safe-dist is not given, R in [0.5, 0.8] (default 0.6)"},
      {"seed", "N", "seed of the planner and the analysis subsample (default 1)"},
      {"max-time", "S", "planning time budget [s] (default 5)"},
      {"max-iterations", "N", "planning iteration budget (default 1000000)"},
      {"algorithm", "NAME",
       "auto (default: one target-oriented tree, the goal tree joins if it stalls) | one-tree | bidirectional | paper "
       "(Algorithms 1-2 as stated)"},
      {"bidirectional", "", "the same as --algorithm bidirectional"},
      {"optimize-time", "S",
       "after the first path, keep shortening it for S s (restarts + shortcut passes; default 0: off)"},
      {"optimize-rounds", "N",
       "with --optimize-time: at most N restarts (default 0 = as many as fit; a cap reached before the time makes the "
       "output deterministic)"},
      {"free-space-tries", "N",
       "redraw a random sample that is surely in collision up to N times (default 10; 0 = uniform)"},
      {"random-steps", "N",
       "StepSizes toward a random sample per iteration (default 0 = auto: 50 with --bidirectional on an airborne map, "
       "else 1)"},
      {"smoother", "KIND", "none | shortcut | bspline | minsnap (default minsnap)"},
      {"max-speed", "V", "trajectory speed limit |v| [m/s] (default 5)"},
      {"max-accel", "A", "trajectory acceleration limit |a| [m/s^2] (default 3)"},
      {"max-vertical-speed", "V", "optional limit on |v_z| [m/s]"},
      {"max-vertical-accel", "A", "optional limit on |a_z| [m/s^2]"},
      {"sample-rate", "HZ", "trajectory.csv rows per second (default 100)"},
      {"yaw", "MODE", "velocity (face the direction of travel, default) or fixed"},
      {"fixed-yaw", "RAD", "yaw for --yaw fixed [rad] (default 0)"},
      {"map-kind", "KIND", "airborne (default: below the surface is solid) or full3d"},
      {"ceiling", "Z", "top of the C-space, absolute altitude [m] (default: over the tallest structure)"},
      {"bounds", "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX",
       "the C-space box [m] (default: a .3dmap's declared grid, else the points' footprint; x, y within the scan)"},
      {"min-density", "D", "FAIL below this surface density [pts/m^2] (default 0.25)"},
      {"holes", "KIND",
       "unknown (default: an unscanned area inside the map, --max-gap wide, is kept out like an obstacle) "
       "or free (the area is known to be open, e.g. water)"},
      {"max-gap", "M", "an empty area that holds a square of this side [m] is a hole (default 20)"},
      {"remove-outliers", "", "statistical outlier removal (opt-in)"},
      {"voxel-size", "M", "voxel-grid downsampling [m] (opt-in)"},
      {"keep-duplicates", "", "do not drop exact duplicate points"},
      {"wind-envelope", "V",
       "flight check: fly the trajectory in V m/s of wind from several directions and re-plan with a margin where a "
       "flight misses S (default 0: off)"},
      {"gust-intensity", "G", "flight check: gust std per axis [m/s] (default 0.3 x --wind-envelope)"},
      {"envelope-directions", "N", "flight check: wind directions, 360/N degrees apart (default 8)"},
      {"envelope-seeds", "N", "flight check: gust seeds per direction (default 1)"},
      {"out", "DIR", "output directory (default torrt_out)"},
      {"config", "FILE", "YAML-style 'key: value' file with any of these flags"},
      {"analyze-only", "", "print the map analysis, write DIR/analysis.json, stop"},
      {"export-map", "FILE",
       "also write the (cleaned) map in the file's frame, .ply .xyz .txt .csv; a bare name goes into --out"},
      {"quiet", "", "no summary on stdout"},
      {"help", "", "this text"},
  };
}

/// The shortest --step-size / --safe-dist accepted [m].
constexpr double kMinLengthM = 0.01;

std::string pathCsv(const Path& path, const Vec3& offset) {
  std::string out = "x_m,y_m,z_m\n";
  char buf[128];
  for (const auto& p : path) {
    const Vec3 q = p + offset;
    std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f\n", q.x(), q.y(), q.z());
    out += buf;
  }
  return out;
}

/// --export-map FILE going into `dir`: a map format torrt reads, and never a name that would
/// overwrite an output of this run or of a flight in --out, or one of the input map files (every
/// tile, directories expanded).
void checkExportName(const std::string& name, const std::string& dir, const std::string& out_dir,
                     const std::vector<std::string>& input_maps) {
  if (name.empty() || name == "." || name == "..") throw UsageError("--export-map: '" + name + "' is not a file name");
  if (!isMapFileTextName(name))
    throw UsageError("--export-map: '" + name + "': the extension must be .ply, .xyz, .txt or .csv (any case)");
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(fs::absolute(fs::path(dir) / name, ec), ec);
  const fs::path out = fs::weakly_canonical(fs::absolute(out_dir, ec), ec);
  if (target.parent_path() == out)
    for (const char* app : {"torrt_plan", "torrt_fly"})
      for (const std::string& o : outputNames(app))
        if (o == target.filename().string())
          throw UsageError("--export-map: '" + name + "' would overwrite " + std::string(app) + "'s " + o +
                           " in --out " + out_dir);
  for (const std::string& input : input_maps)
    if (fs::exists(input, ec) && fs::equivalent(input, target, ec))
      throw UsageError("--export-map: '" + name + "' is the input map " + input);
}

/// For a --coords lonlat endpoint the checker refused: the lon,lat,alt as typed, and a hint when
/// the same numbers with lon and lat swapped land inside the C-space.
std::string lonLatEcho(const PlanMission& mission, const CollisionChecker& checker, const PointCloudMap& map,
                       const char* flag, const std::string& typed) {
  std::string out = " (typed " + std::string(flag) + " " + typed + " as lon,lat,alt)";
  Vec3 v;
  if (std::sscanf(typed.c_str(), "%lf,%lf,%lf", &v.x(), &v.y(), &v.z()) != 3 || std::fabs(v.x()) > 90.0) return out;
  try {
    const Vec3 swapped = map.toLocal(mission.transform().fromLonLat(LonLat{v.y(), v.x()}, v.z()));
    if (checker.cspace().contains(swapped))
      out += "; with lon and lat swapped (" + formatNumber(v.y()) + "," + formatNumber(v.x()) + "," +
             formatNumber(v.z()) + ") it is inside the map: lon comes first";
  } catch (const Error&) {
  }
  return out;
}

int run(int argc, char** argv) {
  std::vector<FlagSpec> specs = withMissionFlags(flags()), map_specs = mapReadFlags();
  specs.insert(specs.begin() + 1, map_specs.begin(), map_specs.end());
  Args args("torrt_plan", specs);
  args.parse(argc, argv);
  if (args.has("help")) {
    std::cout << helpText(kUsage, args);
    return kExitOk;
  }
  if (args.has("config")) args.mergeConfigFile(args.str("config"));
  const bool quiet = args.has("quiet");
  const auto t_all = std::chrono::steady_clock::now();

  // ---- options (all validated before any work)
  const MapKind kind = parseMapKind(args.str("map-kind", "airborne"), "--map-kind");
  CleaningOptions cleaning;
  cleaning.drop_duplicates = !args.has("keep-duplicates");
  cleaning.remove_outliers = args.has("remove-outliers");
  cleaning.voxel_size_m = args.num("voxel-size", 0.0);
  if (cleaning.voxel_size_m < 0) throw UsageError("--voxel-size: must be >= 0");
  AnalysisOptions aopt;
  aopt.map_kind = kind;
  aopt.seed = args.u64("seed", 1);
  aopt.step_size_m = args.optNum("step-size");
  aopt.safe_distance_m = args.optNum("safe-dist");
  aopt.safe_ratio = args.num("safe-ratio", 0.6);
  aopt.ceiling_m = args.optNum("ceiling");
  if (args.has("bounds")) aopt.bounds_m = parseBox("bounds", args.str("bounds"));
  aopt.min_density_ptsm2 = args.num("min-density", 0.25);
  aopt.validate();  // InvalidArgument -> exit 2, like a UsageError (runMain)
  // Lengths below a centimetre are typos, not requests, like absurd speeds (docs/reliability.md):
  // a 1e-6 m StepSize would certify with S = 0.6 um and never reach anything.
  if (aopt.step_size_m && *aopt.step_size_m < kMinLengthM)
    throw UsageError("--step-size: " + args.str("step-size") + " m is below " + formatNumber(kMinLengthM) +
                     " m (S would be " +
                     formatNumber(aopt.safe_distance_m.value_or(aopt.safe_ratio * *aopt.step_size_m)) + " m)");
  if (aopt.safe_distance_m && *aopt.safe_distance_m < kMinLengthM)
    throw UsageError("--safe-dist: " + args.str("safe-dist") + " m is below " + formatNumber(kMinLengthM) + " m");
  if (cleaning.voxel_size_m > 0.0 && cleaning.voxel_size_m < 1e-3)
    throw UsageError("--voxel-size: " + args.str("voxel-size") + " m is below 0.001 m");
  RrtOptions ropt;
  ropt.goal_bias = args.num("goal-bias", 0.1);
  ropt.seed = aopt.seed;
  ropt.max_time_s = args.num("max-time", 5.0);
  ropt.max_iterations = args.u64("max-iterations", 1000000);
  RrtAlgorithm algorithm = parseRrtAlgorithm(args.str("algorithm", "auto"), "--algorithm");
  if (args.has("bidirectional")) {
    if (args.has("algorithm") && algorithm != RrtAlgorithm::Bidirectional)
      throw UsageError("--bidirectional: contradicts --algorithm " + args.str("algorithm"));
    algorithm = RrtAlgorithm::Bidirectional;
  }
  ropt = withAlgorithm(ropt, algorithm);
  AnytimeOptions anytime;
  anytime.time_s = args.num("optimize-time", 0.0);
  anytime.max_rounds = args.u64("optimize-rounds", 0);
  const bool optimize = anytime.time_s > 0.0;
  if (anytime.time_s < 0.0 || anytime.time_s > 3600.0)
    throw UsageError("--optimize-time: '" + args.str("optimize-time") + "' must be in [0, 3600] s");
  {
    const std::uint64_t tries = args.u64("free-space-tries", static_cast<std::uint64_t>(ropt.free_space_tries));
    if (tries > 1000)
      throw UsageError("--free-space-tries: '" + args.str("free-space-tries") + "' must be in [0, 1000]");
    ropt.free_space_tries = static_cast<int>(tries);
    const std::uint64_t steps = args.u64("random-steps", 0);
    if (steps > 100000) throw UsageError("--random-steps: '" + args.str("random-steps") + "' must be in [0, 100000]");
    ropt.random_steps = static_cast<int>(steps);
  }
  ropt.step_size_m = aopt.step_size_m.value_or(1.0);
  ropt.validate();
  SmoothingOptions sopt;
  {
    sopt.kind = parseSmootherKind(args.str("smoother", "minsnap"), "--smoother");
    sopt.limits.max_speed_mps = args.num("max-speed", sopt.limits.max_speed_mps);
    sopt.limits.max_accel_mps2 = args.num("max-accel", sopt.limits.max_accel_mps2);
    sopt.limits.max_vertical_speed_mps = args.optNum("max-vertical-speed");
    sopt.limits.max_vertical_accel_mps2 = args.optNum("max-vertical-accel");
    sopt.sample_rate_hz = args.num("sample-rate", sopt.sample_rate_hz);
    sopt.yaw_mode = parseYawMode(args.str("yaw", "velocity"), "--yaw");
    sopt.fixed_yaw_rad = args.num("fixed-yaw", 0.0);
    sopt.shortcut.seed = aopt.seed;
    sopt.validate();
    // Physically absurd limits are typos, not requests (documented in docs/reliability.md).
    if (sopt.limits.max_speed_mps > 100.0)
      throw UsageError("--max-speed: " + args.str("max-speed") + " m/s is above 100 m/s");
    if (sopt.limits.max_accel_mps2 > 100.0)
      throw UsageError("--max-accel: " + args.str("max-accel") + " m/s^2 is above 100 m/s^2");
  }
  const MissionSettings mission_settings = parseMissionSettings(args);
  const RouteSettings route_settings = parseRouteSettings(args);
  FlightCheckOptions fco;
  {
    WindEnvelope& e = fco.envelope;
    e.wind_mps = args.num("wind-envelope", 0.0);
    e.gust_intensity_mps = args.num("gust-intensity", 0.3 * e.wind_mps);
    const std::uint64_t dirs = args.u64("envelope-directions", 8), seeds = args.u64("envelope-seeds", 1);
    if (dirs < 1 || dirs > 360)
      throw UsageError("--envelope-directions: '" + args.str("envelope-directions") + "' must be in [1, 360]");
    if (seeds < 1 || seeds > 100)
      throw UsageError("--envelope-seeds: '" + args.str("envelope-seeds") + "' must be in [1, 100]");
    e.directions = static_cast<int>(dirs);
    e.seeds_per_direction = static_cast<int>(seeds);
    e.seed = aopt.seed;
    fco.model.sample_rate_hz = sopt.sample_rate_hz;
    fco.validate();  // InvalidArgument -> exit 2
  }
  const bool flight_check = fco.envelope.wind_mps > 0.0 || fco.envelope.gust_intensity_mps > 0.0;
  CoverageOptions coverage_options;
  coverage_options.max_gap_m = args.num("max-gap", coverage_options.max_gap_m);
  if (!(coverage_options.max_gap_m >= 1.0) || coverage_options.max_gap_m > 10000.0)
    throw UsageError("--max-gap: '" + args.str("max-gap") + "' must be in [1, 10000] m");
  const std::string holes_kind = args.str("holes", "unknown");
  if (holes_kind != "unknown" && holes_kind != "free")
    throw UsageError("--holes: '" + holes_kind + "' is not unknown or free");
  const bool holes_unknown = holes_kind == "unknown";
  const std::string out_dir = args.str("out", "torrt_out");
  const bool analyze_only = args.has("analyze-only");
  const bool embedded = !args.has("map");
  std::optional<PresetQuery> preset;
  if (args.has("preset")) {
    const auto id = args.u64("preset", 0);
    for (const auto& q : campusPresets())
      if (static_cast<std::uint64_t>(q.id) == id) preset = q;
    if (!preset) throw UsageError("--preset: '" + args.str("preset") + "' is not 1, 2 or 3");
    if (!embedded)
      throw UsageError("--preset: the presets are for the embedded campus map; drop --map or give --start/--goal");
  }
  if (!analyze_only && !preset && (!args.has("start") || !args.has("goal")))
    throw UsageError("--start and --goal are required (or --preset N, or --analyze-only)");
  Vec3 start_file = preset ? preset->start : Vec3::Zero(), goal_file = preset ? preset->goal : Vec3::Zero();
  if (args.has("start")) start_file = args.vec3("start");
  if (args.has("goal")) goal_file = args.vec3("goal");
  if (!analyze_only && (start_file - goal_file).norm() < 1e-9)
    throw UsageError("--start and --goal are the same point " + formatVec(start_file));

  if (args.has("export-map")) {
    const std::filesystem::path f(args.str("export-map"));
    checkExportName(f.filename().string(), f.has_parent_path() ? f.parent_path().string() : out_dir, out_dir,
                    embedded ? std::vector<std::string>{} : withOrigin(args, "map", [&] { return mapPaths(args); }));
  }
  // --waypoints / --return-home: the legs of a waypoint mission. Map-frame waypoints are read here,
  // before the map, so that they centre --crop-margin with the start and the goal (home is the
  // start); lon/lat ones convert only with the map's CRS, after the map is loaded.
  std::optional<MissionRoute> route;
  if (!analyze_only && !mission_settings.lonlat) route = MissionRoute::make(route_settings, false, nullptr);
  if (mission_settings.lonlat && args.has("crop-margin"))
    throw UsageError(
        "--crop-margin: not with --coords lonlat (the lon/lat points convert to the map's frame only after "
        "the map is loaded); give --crop X0,Y0,X1,Y1 in the map's frame");
  const auto corridorOf = [&] {
    std::vector<Vec3> c;
    if (analyze_only) return c;
    c = {start_file, goal_file};
    if (route) c.insert(c.end(), route->waypointsFileFrame().begin(), route->waypointsFileFrame().end());
    return c;
  };
  const MapReadOptions read_options = parseMapReadOptions(args, corridorOf(), embedded);

  // ---- map
  auto t0 = std::chrono::steady_clock::now();
  // Three views of the scan (map/point_cloud_map.hpp, MapViews): `map` is the cleaned one the
  // analysis reads; the checker certifies against `views.certified` with S + views.inflation_m;
  // every reported clearance is measured against `views.as_read`.
  MapViews views;
  std::string format;
  RawCloud file_info;  // what the map file said about itself: CRS, units, classes
  if (embedded) {
    std::vector<Vec3> campus;
    for (const Vec3f& p : generateCampus()) campus.push_back(p.cast<double>());
    views = makeMapViews(std::move(campus), cleaning, kDefaultMapName);
    format = "generated";
  } else {
    views = withOrigin(args, "map", [&] {
      return loadPlanMapViews(mapPaths(args), cleaning, read_options, mission_settings, &file_info);
    });
    format = file_info.format;
  }
  const MapPtr map = views.cleaned;
  aopt.coordinate_step_m = file_info.coordinate_step_m;
  const double load_s = secondsSince(t0);
  applyMapBounds(aopt, file_info, *map);  // InvalidArgument -> exit 2
  // A known CRS (--crs or the map file's) adds the mission files; --coords lonlat converts here.
  std::optional<PlanMission> mission;
  if (!analyze_only) mission = PlanMission::make(mission_settings, file_info, *map, start_file, goal_file);
  if (!analyze_only && mission_settings.lonlat) route = MissionRoute::make(route_settings, true, &mission->transform());
  if (route && flight_check)
    throw UsageError(
        "--wind-envelope: not with --waypoints or --return-home (the flight check re-plans start to goal and would "
        "drop the route)");
  if (route && optimize)
    throw UsageError(
        "--optimize-time: not with --waypoints or --return-home (the restarts plan start to goal and would drop the "
        "route)");

  // Parameters that only make sense relative to the map.
  if (const MapRelativeProblem p = mapRelativeProblem(*map, aopt); p.field != MapRelativeProblem::Field::None) {
    using Field = MapRelativeProblem::Field;
    const char* flag = p.field == Field::StepSize       ? "step-size"
                       : p.field == Field::SafeDistance ? "safe-dist"
                                                        : "ceiling";
    throw UsageError(std::string("--") + flag + ": " + args.str(flag) + " " + p.what);
  }

  // ---- analysis (Algorithm 3)
  t0 = std::chrono::steady_clock::now();
  MapAnalysis an = analyzeMap(*map, aopt);
  // The corridor in the file frame (--coords lonlat converted by now): start, goal, waypoints.
  // A crop must hold every point within the largest clearance any stage certifies: S + the
  // voxel inflation, + the mission margin the exported legs keep, + the flight check's largest
  // margin (up to S) where a wind envelope is flown.
  const double claimed_beyond_s =
      views.inflation_m + (mission ? mission->marginM() : 0.0) +
      (flight_check ? (fco.max_margin_m < 0.0 ? an.safe_distance_m + views.inflation_m : fco.max_margin_m) : 0.0);
  const std::optional<Json> crop_json = restrictToCrop(an, *map, read_options, corridorOf(), claimed_beyond_s);
  const double analysis_s = secondsSince(t0);
  const Vec3 off = map->offset();

  // Holes: unscanned areas inside the map's box (collision/coverage.hpp), unknown space unless
  // --holes free. A .3dmap declares its grid known space: no holes there.
  CoverageReport coverage;
  if (!file_info.declared_bounds) coverage = findCoverageHoles(views.as_read->points(), coverage_options);
  if (!coverage.holes.empty()) {
    const Aabb& b = coverage.largest;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "torrt_plan: warning: the map has %zu hole rectangle(s), %.0f m^2 with no point inside its box (an "
                  "empty square of %g m or more), the largest %.1f x %.1f m at %s: %s\n",
                  coverage.holes.size(), coverage.hole_area_m2, coverage.max_gap_m, b.max_m.x() - b.min_m.x(),
                  b.max_m.y() - b.min_m.y(), formatVec(map->toFile(Vec3(b.min_m.x(), b.min_m.y(), 0))).c_str(),
                  holes_unknown ? "kept out as unknown space (--holes free if the area is open)"
                                : "planned through as free space (--holes free)");
    std::cerr << buf;
  }

  // The holes as the checker's keep-out prisms (made once: the endpoint check and the checker).
  const std::vector<PrismZone> hole_zones = holes_unknown ? holeZones(coverage) : std::vector<PrismZone>{};
  // An endpoint in or within the required clearance of a hole: named before anything else.
  const double required = an.safe_distance_m + views.inflation_m + (mission ? mission->marginM() : 0.0);
  if (!analyze_only && an.ok && holes_unknown && !coverage.holes.empty())
    for (const auto& [p, flag] :
         {std::pair<Vec3, const char*>{map->toLocal(start_file), "--start"}, {map->toLocal(goal_file), "--goal"}}) {
      const ZoneProximity zp = zoneProximity(hole_zones, p);
      if (zp.zone < 0 || zp.clearance_m >= required) continue;
      const Aabb& h = coverage.holes[static_cast<std::size_t>(zp.zone)];
      const Vec3 lo = map->toFile(Vec3(h.min_m.x(), h.min_m.y(), 0)),
                 hi = map->toFile(Vec3(h.max_m.x(), h.max_m.y(), 0));
      char box[160];
      std::snprintf(box, sizeof box, "%.3f,%.3f,%.3f,%.3f", lo.x(), lo.y(), hi.x(), hi.y());
      throw UsageError(std::string(flag) + " " + formatVec(map->toFile(p)) + " is " +
                       (zp.inside ? "inside" : formatNumber(zp.clearance_m) + " m from") +
                       " an unscanned area of the map (hole " + box + ": no point in a square of " +
                       formatNumber(coverage.max_gap_m) + " m or more; --holes free if the area is open)");
    }
  // Home, the take-off point the mission's altitudes are relative to: said on stderr, whatever
  // --quiet, because a crew must take off there.
  if (mission && an.ok) {
    const std::string home = mission->chooseHome(*map, embedded ? std::vector<std::string>{} : mapPaths(args),
                                                 read_options, map->toLocal(start_file));
    std::cerr << "torrt_plan: note: " << home << "\n";
  }

  Json plan = Json::object();
  plan.set("torrt_version", "0.1.0");
  Json map_json = toJson(*map, kind, format);
  setMapFrame(map_json, embedded ? nullptr : &file_info);
  if (crop_json) map_json.set("crop", *crop_json);
  {
    Json cov = Json::object();
    cov.set("checked", !file_info.declared_bounds.has_value());
    cov.set("max_gap_m", coverage.max_gap_m);
    cov.set("cell_m", coverage.cell_m);
    cov.set("empty_cells", coverage.empty_cells);
    cov.set("cells", coverage.cells_x * coverage.cells_y);
    cov.set("hole_area_m2", coverage.hole_area_m2);
    Json holes = Json::array();
    for (const Aabb& h : coverage.holes) {
      const Vec3 lo = map->toFile(Vec3(h.min_m.x(), h.min_m.y(), 0)),
                 hi = map->toFile(Vec3(h.max_m.x(), h.max_m.y(), 0));
      holes.push(Json::array({lo.x(), lo.y(), hi.x(), hi.y()}));
    }
    cov.set("holes_m", holes);
    cov.set("holes", holes_kind);
    cov.set("rule", file_info.declared_bounds
                        ? "the map declares its grid known space: no holes"
                        : "an area of the map's x-y box with no point that holds a square of max_gap_m is a hole "
                          "(holes_m: X0,Y0,X1,Y1 rectangles, every height); holes 'unknown' keeps paths S from them "
                          "like obstacles, 'free' (--holes free) plans through them");
    map_json.set("coverage", cov);
  }
  plan.set("map", map_json);
  plan.set("analysis", toJson(an, off));
  OutputSet outputs(out_dir);
  // plan.json and analysis.json both begin with the version, the map and its analysis: an output
  // in --out that begins so belongs to this map and analysis (removeStaleOutputs keeps it).
  std::string same_analysis = plan.dump();
  same_analysis = same_analysis.substr(0, same_analysis.rfind("\n}")) + ",";
  if (!quiet) std::cout << analysisText(an, *map);
  // --export-map FILE: written at the end with the other outputs.
  std::optional<OutputSet> exported;
  if (args.has("export-map")) {
    const std::filesystem::path f(args.str("export-map"));
    // A bare file name goes into the output directory, next to the plan.
    const std::string dir = f.has_parent_path() ? f.parent_path().string() : out_dir;
    std::string note = "CRS " + (file_info.crs.empty() ? std::string("not stated by the source") : file_info.crs);
    if (file_info.unit_to_m != 1.0 || file_info.vertical_unit_to_m != 1.0) note += ", file units scaled to metres";
    note += "; exported by torrt_plan from " + map->source();  // the files joined by ", "

    exported.emplace(dir);
    exported->add(f.filename().string(), mapFileText(*map, f.filename().string(), note));
  }
  if (!an.ok) {
    std::cerr << "torrt_plan: error: map " << map->source() << " is unusable: " << an.failure << "\n";
    return kExitMapUnusable;
  }
  if (analyze_only) {
    plan.set("status", "analyzed");
    outputs.add(out::kAnalysisJson, plan.dump());
    // A plan of this map and analysis (and its flights) stays; any other run's files go.
    std::vector<std::string> keep;
    if (outputStartsWith(out_dir, out::kPlanJson, same_analysis))
      for (const char* app : {"torrt_plan", "torrt_fly"})
        for (const std::string& n : outputNames(app)) keep.push_back(n);
    outputs.commit();
    if (exported) exported->commit();
    removeStaleOutputs(out_dir, {"torrt_plan", "torrt_fly"}, {out::kAnalysisJson}, keep);
    if (!quiet) std::cout << "wrote " << out_dir << "/" << out::kAnalysisJson << "\n";
    return kExitOk;
  }

  // The scene outputs' decimation and encoding of the map need nothing but the map: they run
  // beside the planning (their result does not depend on when they run).
  std::future<SceneCloud> scene_cloud = std::async(std::launch::async, [map] {
    SceneCloud c = decimateScene(map->points());
    encodeScenePage(c);  // and scene.html's encoding of the points
    return c;
  });

  // ---- plan (Algorithms 1, 2, 4)
  // The checker certifies against views.certified with S + views.inflation_m; a mission adds its
  // margin and the --geofence zones as obstacles.
  CheckerOptions copt = checkerOptions(an);
  copt.safe_distance_m += views.inflation_m;
  copt.zones = hole_zones;
  t0 = std::chrono::steady_clock::now();
  auto checker = mission ? mission->plannerChecker(views.certified, copt, start_file, goal_file)
                         : makeKdTreeChecker(views.certified, copt);
  const double checker_s = secondsSince(t0);
  ropt.step_size_m = an.step_size_m;
  TargetRrt planner(checker, ropt);
  const Vec3 start = map->toLocal(start_file), goal = map->toLocal(goal_file);
  PlanResult res =
      route ? route->solve(planner, *checker, *map, start, goal, sopt.shortcut) : planner.solve(start, goal);
  if (res.status == PlanStatus::InvalidStart || res.status == PlanStatus::InvalidGoal) {
    // Report in file coordinates.
    const bool bad_start = res.status == PlanStatus::InvalidStart;
    const char* flag = bad_start ? "--start" : "--goal";
    std::string msg = describeEndpointProblem(*checker, bad_start ? start : goal, flag, off);
    if (mission_settings.lonlat)
      msg += lonLatEcho(*mission, *checker, *map, flag, args.str(bad_start ? "start" : "goal"));
    if (views.inflation_m > 0.0) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    " (against the voxel centroids: S %.3f m + %.3f m, the voxel diagonal of --voxel-size %s)",
                    an.safe_distance_m, views.inflation_m, args.str("voxel-size").c_str());
      msg += buf;
    }
    if (msg.find("outside the C-space") != std::string::npos) msg += "; --bounds (or --ceiling) sets the box";
    throw UsageError(msg);
  }
  if (!res.solved()) {
    std::cerr << "torrt_plan: no path: " << res.message << " (" << res.iterations << " iterations, tree "
              << res.tree_size << " nodes, seed " << res.seed << ")\n";
    return kExitNoResult;
  }

  // ---- anytime shortening (--optimize-time): the shortest certified path of the restarts
  std::optional<AnytimeResult> shortened;
  const PlanResult first = res;
  if (optimize) {
    shortened = shortenAnytime(checker, ropt, res, anytime);
    res.path = shortened->path;
    res.length_m = shortened->final_length_m;
  }

  // ---- verify: every edge re-certified, and the clearance measured densely
  t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i + 1 < res.path.size(); ++i) {
    const SegmentCheck sc = checker->checkSegment(res.path[i], res.path[i + 1]);
    if (!sc.free) {
      std::cerr << "torrt_plan: internal error: edge " << i << " failed re-certification (" << toString(sc.reason)
                << ")\n";
      return kExitInternal;
    }
  }
  const double verify_s = secondsSince(t0);

  // ---- smoothing (shortcut / B-spline / min-snap), certified along the continuous curve
  SmoothingResult sm = route ? route->smooth(*checker, sopt) : smoothPath(res.path, *checker, sopt);
  std::string optimized_smoothing = "ok";
  if (shortened && sm.trajectory.empty()) {  // the smoother could not use the shortened path: the first one
    optimized_smoothing = toString(sm.status) + " on the shortened path (" + sm.message + "): smoothed the first path";
    res = first;
    sm = smoothPath(res.path, *checker, sopt);
  }
  if (sm.trajectory.empty()) {
    std::cerr << "torrt_plan: no trajectory: " << toString(sm.status) << ": " << sm.message << "\n";
    return kExitNoResult;
  }
  if (!sm.certified) {
    std::cerr << "torrt_plan: internal error: the smoother returned an uncertified trajectory\n";
    return kExitInternal;
  }
  // ---- flight check (--wind-envelope): fly the envelope; re-plan with a margin where a flight misses S
  std::optional<FlightCheckResult> fc;
  if (flight_check) {
    fc = flightCheck(res, sm, checker, *views.as_read, ropt, sopt, fco);  // flown clearance: against the points as read
    if (fc->margin_m > 0.0) {
      res = fc->plan;
      sm = fc->smoothing;
    }
  }
  const Path& waypoints = sm.waypoints;
  if (route) route->requireStopsOn(waypoints);  // every stop is on path.csv, in order
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    if (!checker->checkSegment(waypoints[i], waypoints[i + 1]).free) {
      std::cerr << "torrt_plan: internal error: smoothed waypoint edge " << i << " failed re-certification\n";
      return kExitInternal;
    }
  }

  // Reported clearances are the truth under the map's rule (exact for the polylines; for the
  // trajectory, exact for its 100 Hz chords less their largest deviation from the curve).
  // The still-air flight (below) only reads the trajectory: it is flown meanwhile.
  std::future<FlightEstimate> calm_flight =
      std::async(std::launch::async, [&] { return estimateFlight(sm.trajectory, fco.model); });
  // The index covers the reported polylines only (and every point within its cap of them).
  Aabb reported;
  for (const Vec3& q : res.path) reported.extend(q);
  for (const Vec3& q : waypoints) reported.extend(q);
  for (const FlatState& f : sm.trajectory.sample(0.01)) reported.extend(f.p_w_m);
  t0 = std::chrono::steady_clock::now();
  const ClearanceIndex truth(*views.as_read, kind, reported);
  const PathClearance rrt_truth = truth.path(res.path);
  const PathClearance wp_truth = truth.path(waypoints);
  const TrajectoryClearance traj_truth = truth.trajectory(sm.trajectory, sm.max_accel_mps2);
  const double clearance_s = secondsSince(t0);

  Json params = Json::object();
  params.set("start_m", vecJson(start_file));
  params.set("goal_m", vecJson(goal_file));
  if (preset) params.set("preset", preset->id);
  params.set("map_kind", toString(kind));
  params.set("step_size_m", an.step_size_m);
  params.set("safe_distance_m", an.safe_distance_m);
  params.set("analysis", toJson(aopt));
  params.set("rrt", toJson(ropt, checker->mapKind()));
  params.set("cleaning", toJson(cleaning));
  params.set("smoothing", toJson(sopt));
  if (flight_check) params.set("wind_envelope", toJson(fco.envelope));
  params.set("command_line", givenJson(args));
  plan.set("parameters", params);
  plan.set("status", toString(res.status));
  plan.set("smoothing_status", toString(sm.status));
  // Each figure names what it measures: path.csv's (the shortcut waypoints) plainly, the raw RRT
  // path's with rrt_.
  Json result = toJson(res);
  result.erase("waypoints");
  result.erase("path_length_m");
  result.set("planner", planner.name());
  result.set("algorithm",
             Json::object().set("name", toString(algorithm)).set("why", algorithmNote(algorithm, ropt, res)));
  result.set("rrt_waypoints", res.path.size());
  result.set("rrt_path_length_m", res.length_m);
  result.set("rrt_min_clearance_m", rrt_truth.clearance_m);
  result.set("waypoints", waypoints.size());
  result.set("path_length_m", pathLength(waypoints));
  result.set("straight_line_m", (goal - start).norm());
  result.set("min_clearance_m", wp_truth.clearance_m);
  result.set("min_clearance_at_m", vecJson(map->toFile(wp_truth.at)));
  if (shortened)
    result.set("optimization", Json::object()
                                   .set("time_budget_s", anytime.time_s)
                                   .set("max_rounds", anytime.max_rounds)
                                   .set("rounds", shortened->rounds)
                                   .set("improvements", shortened->improvements)
                                   .set("first_length_m", shortened->first_length_m)
                                   .set("final_length_m", shortened->final_length_m)
                                   .set("smoothing", optimized_smoothing));
  plan.set("result", result);
  Json smoothing = toJson(sm);
  smoothing.erase("smoothing_time_s");  // wall clock: in "timing", so the rest stays byte-identical
  // Against the voxel centroids the certificate holds S + inflation: less that, it bounds the
  // clearance from the points as read.
  if (views.inflation_m > 0.0) smoothing.set("certificate_min_clearance_m", sm.min_clearance_m - views.inflation_m);
  smoothing.set("trajectory_min_clearance_m", traj_truth.clearance_m);
  smoothing.set("trajectory_min_clearance_t_s", traj_truth.t_s);
  plan.set("smoothing", smoothing);
  if (views.certified != views.as_read || views.cleaned != views.as_read) {
    // Only with cleaning: the default plan.json stays as it is.
    Json cert = Json::object();
    cert.set("against",
             views.inflation_m > 0.0 ? "voxel centroids, S inflated by the voxel diagonal" : "the points as read");
    cert.set("points", views.certified->size());
    cert.set("safe_distance_m", an.safe_distance_m);
    cert.set("inflation_m", views.inflation_m);
    cert.set("checker_safe_distance_m", checker->safeDistance());
    cert.set("outliers",
             cleaning.remove_outliers ? "removed from the analysis only; they stay obstacles" : "not removed");
    cert.set("clearances_against", "the points as read");
    cert.set("points_as_read", views.as_read->size());
    plan.set("certificate", cert);
  }
  outputs.add(out::kPathCsv, pathCsv(waypoints, off));
  outputs.add(out::kTrajectoryCsv, trajectoryCsv(sm.trajectory, sopt.sample_rate_hz, off));
  Path flown;
  for (const auto& smp : sm.trajectory.sample(0.05)) flown.push_back(smp.p_w_m);
  t0 = std::chrono::steady_clock::now();
  const SceneCloud cloud = scene_cloud.get();
  // scene.ply is written on a thread of its own while scene.html is (both only read).
  const std::vector<ColoredPath> scene_paths = {ColoredPath{res.path, 255, 60, 60}, ColoredPath{waypoints, 40, 90, 255},
                                                ColoredPath{flown, 40, 220, 40}};
  std::future<std::string> scene_ply =
      std::async(std::launch::async, [&] { return scenePly(*map, cloud, scene_paths); });
  // The flight check's last round, every 10th logged sample (50 Hz), on the page's time slider.
  std::vector<SceneHtmlFlight> check_flights;
  if (fc && !fc->rounds.empty()) {
    for (const CheckFlight& f : fc->rounds.back().flights) {
      SceneHtmlFlight h;
      char name[96];
      const auto r1 = [](double v) { return std::round(v * 10.0) / 10.0 + 0.0; };  // no "-0.0"
      std::snprintf(name, sizeof name, "check wind %.1f,%.1f m/s seed %llu", r1(f.wind_w_mps.x()), r1(f.wind_w_mps.y()),
                    static_cast<unsigned long long>(f.seed));
      h.name = name;
      for (std::size_t i = 0; i < f.t_s.size(); i += 10) {
        h.t_s.push_back(f.t_s[i]);
        h.position_m.push_back(f.flown_m[i]);
        h.value.push_back(f.error_m[i]);
      }
      check_flights.push_back(std::move(h));
    }
  }
  outputs.add(out::kSceneHtml, planSceneHtml({map.get(),
                                              &cloud,
                                              &an,
                                              &res,
                                              &sm,
                                              planner.name(),
                                              rrt_truth.clearance_m,
                                              wp_truth.clearance_m,
                                              traj_truth.clearance_m,
                                              {},
                                              check_flights}));
  outputs.add(out::kScenePly, scene_ply.get());
  // Still air: the flight and energy torrt_fly reports for this trajectory without wind (flown
  // meanwhile, beside the clearance report and the scene outputs).
  const FlightEstimate calm = calm_flight.get();
  plan.set("still_air_flight", Json::object()
                                   .set("status", toString(calm.flight.status))
                                   .set("energy", toJson(calm.energy))
                                   .set("rms_error_m", calm.flight.metrics.rms_position_error_m)
                                   .set("power_model", toJson(fco.model.power)));
  if (fc) {
    Json j = toJson(*fc, off);
    j.set("note", "flown in simulation with torrt's vehicle and controller model; a real autopilot tracks differently");
    plan.set("flight_check", j);
  } else {
    plan.set("flight_check",
             Json::object()
                 .set("status", "not_flight_checked")
                 .set("note", "no --wind-envelope given: the trajectory was not flown before it was written"));
  }

  // Wall-clock numbers vary run to run: they live in this object only, so the rest of the
  // outputs are byte-identical for the same inputs and seed.
  Json timing = Json::object();
  timing.set("load_s", load_s);
  timing.set("analysis_s", analysis_s);
  timing.set("planning_time_s", res.planning_time_s);
  if (shortened) {
    timing.set("first_path_found_s", res.planning_time_s);
    timing.set("final_path_found_s", res.planning_time_s + shortened->final_found_s);
  }
  timing.set("checker_s", checker_s);
  timing.set("verify_s", verify_s);
  timing.set("smoothing_time_s", sm.smoothing_time_s);
  timing.set("clearance_report_s", clearance_s);
  timing.set("scene_outputs_s", secondsSince(t0));
  timing.set("total_s", secondsSince(t_all));
  if (route) plan.set("route", route->json(*map));
  if (mission)
    for (const std::string& w :
         mission->write(outputs, plan, *map, waypoints, sm, an.safe_distance_m, wp_truth.clearance_m))
      std::cerr << "torrt_plan: warning: " << w << "\n";
  plan.set("timing", timing);
  outputs.add(out::kPlanJson, plan.dump());
  // An analysis of this map and analysis stays; an older plan's files and every flight go.
  std::vector<std::string> keep;
  if (outputStartsWith(out_dir, out::kAnalysisJson, same_analysis)) keep.push_back(out::kAnalysisJson);
  const std::vector<std::string> written = outputs.names();
  outputs.commit();
  if (exported) exported->commit();
  removeStaleOutputs(out_dir, {"torrt_plan", "torrt_fly"}, written, keep);
  if (fc && !fc->passed()) {
    std::cerr << "torrt_plan: flight check " << toString(fc->status) << ": " << fc->message << " (outputs written; see "
              << out_dir << "/" << out::kPlanJson << " flight_check)\n";
    return kExitRetryLimit;
  }

  if (!quiet) {
    std::printf("solved in %.2f ms: %zu waypoints, %.1f m (straight line %.1f m), min clearance %.2f m >= S %.2f m\n",
                res.planning_time_s * 1e3, res.path.size(), res.length_m, (goal - start).norm(), wp_truth.clearance_m,
                checker->safeDistance());  // S, or S + the mission's margin
    std::printf("  %zu iterations, tree %zu nodes, %llu collision queries, seed %llu\n", res.iterations, res.tree_size,
                static_cast<unsigned long long>(res.collision_queries), static_cast<unsigned long long>(res.seed));
    std::printf(
        "%s: %s, %zu waypoints, %.1f m, trajectory %.1f s / %.1f m, max %.2f m/s %.2f m/s^2, min clearance %.2f m "
        "(%.1f ms)\n",
        toString(sopt.kind).c_str(), toString(sm.status).c_str(), waypoints.size(), pathLength(waypoints),
        sm.duration_s, sm.trajectory_length_m, sm.max_speed_mps, sm.max_accel_mps2, traj_truth.clearance_m,
        sm.smoothing_time_s * 1e3);
    if (fc) std::printf("flight check: %s\n", fc->message.c_str());
    std::printf("still air: %.2f Wh over %.1f s (mean %.0f W)\n", calm.energy.energy_Wh, calm.energy.duration_s,
                calm.energy.mean_power_W);
    std::vector<std::string> wrote = {out::kPathCsv, out::kTrajectoryCsv, out::kPlanJson, out::kScenePly,
                                      out::kSceneHtml};
    if (mission)
      for (const std::string& f : missionOutputNames()) wrote.push_back(f);
    std::cout << "wrote " << wroteLine(out_dir, wrote) << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return runMain("torrt_plan", run, argc, argv); }
