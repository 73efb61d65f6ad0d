// torrt_fly: trajectory.csv -> closed-loop quadrotor simulation (paper section 6) -> flight files.
// Thin: parse, call the library, write. See docs/flight.md for the model, outputs and exit codes.
#include "common/cli.hpp"
#include "common/map_flags.hpp"
#include "common/outputs.hpp"
#include "common/pages.hpp"

#include "torrt/collision/checker_options.hpp"

#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/collision/coverage.hpp"
#include "torrt/core/error.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/flight_log.hpp"
#include "torrt/core/json.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/io/report_json.hpp"
#include "torrt/analysis/path_clearance.hpp"
#include "torrt/flightcheck/flown_clearance.hpp"
#include "torrt/sim/energy.hpp"
#include "torrt/io/trajectory_reader.hpp"
#include "torrt/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

using namespace torrt;
using namespace torrt::cli;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: torrt_fly --trajectory FILE|DIR [options]\n"
    "Flies a trajectory (trajectory.csv, or a torrt_plan output directory containing one) with a\n"
    "simulated ~1 kg quadrotor: cascaded controller (paper eqs. 8-11) at --rate Hz, rigid-body\n"
    "dynamics integrated by SUNDIALS CVODE. Writes flight.csv, flight.json and SVG plots.\n\n"
    "options:\n";

std::vector<FlagSpec> flags() {
  return {
      {"trajectory", "FILE", "trajectory.csv, or a directory containing it (required)"},
      {"map", "FILE",
       "map file or directory (repeat for tiles): report the clearance of the flown path under the planner's rules, "
       "and draw the map in flight.html and the plots (default: the plan folder's map, drawn only)",
       true},
      {"map-offset", "X,Y,Z",
       "added to the map file's coordinates, as the plan's --map-offset (default: the one in the plan.json beside the "
       "trajectory)"},
      {"map-kind", "KIND", "airborne (default: below the surface is solid) or full3d"},
      {"safe-dist", "M", "safe distance S [m] for the clearance report (default: from the map analysis)"},
      {"body-radius", "M",
       "vehicle radius [m]: closer to the map than this is a collision (default: arm + rotor radius, 0.352)"},
      {"battery-wh", "WH", "usable battery charge [Wh]: a flight that needs more fails (default: unlimited)"},
      {"wind", "VX,VY,VZ", "constant wind [m/s], world ENU (default 0,0,0)"},
      {"gust-intensity", "M/S", "gust standard deviation per axis [m/s] (default 0: no gusts)"},
      {"gust-time-constant", "S", "gust correlation time L/V [s] (default 1)"},
      {"seed", "N", "seed of gusts and sensor noise (default 1); also the map-analysis seed"},
      {"out", "DIR", "output directory (default: the trajectory's directory)"},
      {"rate", "HZ", "controller rate (zero-order hold between ticks) (default 500)"},
      {"log-rate", "HZ", "rows per second in flight.csv (default 100; metrics use every tick)"},
      {"settle-time", "S", "hover at the last point after the trajectory ends [s] (default 2)"},
      {"integrator", "M", "adams (default) or bdf"},
      {"rtol", "R", "CVODE relative tolerance (default 1e-6)"},
      {"atol", "A", "CVODE absolute tolerance (default 1e-6)"},
      {"restart-each-tick", "", "re-initialise CVODE at every controller tick (slower; default: keep its history)"},
      {"motor-time-constant", "S", "first-order motor lag [s] (default 0: instantaneous)"},
      {"mass-ratio", "R", "controller's mass / true mass (model mismatch, default 1)"},
      {"inertia-ratio", "R", "controller's inertia / true inertia (default 1)"},
      {"position-noise", "M", "sensor noise std on position [m] (default 0)"},
      {"velocity-noise", "M/S", "sensor noise std on velocity [m/s] (default 0)"},
      {"attitude-noise", "RAD", "sensor noise std on attitude [rad] (default 0)"},
      {"rate-noise", "RAD/S", "sensor noise std on body rates [rad/s] (default 0)"},
      {"paper-controller", "", "use eqs. 8-11 verbatim (small-angle eq. 9, F = m (g + a_z), no disturbance observer)"},
      {"observer-bandwidth", "RAD/S",
       "disturbance observer (integral action) poles [rad/s] (default 12; 0 = PD law alone)"},
      {"config", "FILE", "YAML-style 'key: value' file with any of these flags"},
      {"quiet", "", "no summary on stdout"},
      {"help", "", "this text"},
  };
}

/// The longest flight torrt_fly simulates [s], the fastest controller [Hz] and the most rows
/// flight.csv (and the in-memory log, ~0.4 kB a row) may hold.
constexpr double kMaxFlightS = 7200.0;
constexpr double kMaxRateHz = 20000.0;
constexpr double kMaxLogRows = 1e6;

/// Wraps a library InvalidArgument from option validation as a usage error.
template <typename F>
void asUsage(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
}

int run(int argc, char** argv) {
  std::vector<FlagSpec> specs = flags(), map_specs = mapReadFlags(true, "the trajectory's samples");
  specs.insert(specs.begin() + 2, map_specs.begin(), map_specs.end());
  Args args("torrt_fly", specs);
  args.parse(argc, argv);
  if (args.has("help")) {
    std::cout << helpText(kUsage, args);
    return kExitOk;
  }
  if (args.has("config")) args.mergeConfigFile(args.str("config"));
  if (!args.has("trajectory")) throw UsageError("--trajectory is required (see --help)");
  const bool quiet = args.has("quiet");

  // ---- options
  std::string traj_path = args.str("trajectory");
  std::error_code ec;
  const bool traj_is_dir = fs::is_directory(traj_path, ec);
  if (traj_is_dir) traj_path = (fs::path(traj_path) / out::kTrajectoryCsv).string();
  std::string out_dir = args.str("out");
  if (out_dir.empty()) {
    const fs::path parent = fs::path(traj_path).parent_path();
    out_dir = parent.empty() ? "." : parent.string();
  }

  const std::uint64_t seed = args.u64("seed", 1);
  SimOptions sim;
  sim.controller_rate_hz = args.num("rate", 500.0);
  const double log_rate_hz = args.num("log-rate", 100.0);
  if (!(log_rate_hz > 0.0)) throw UsageError("--log-rate: must be positive, got " + args.str("log-rate"));
  if (!(sim.controller_rate_hz > 0.0)) throw UsageError("--rate: must be positive, got " + args.str("rate"));
  sim.log_every_n_ticks = std::max(1, static_cast<int>(std::lround(sim.controller_rate_hz / log_rate_hz)));
  sim.settle_time_s = args.num("settle-time", 2.0);
  asUsage([&] { sim.integrator.method = parseIntegratorMethod(args.str("integrator", "adams"), "--integrator"); });
  sim.integrator.rel_tol = args.num("rtol", sim.integrator.rel_tol);
  sim.integrator.abs_tol = args.num("atol", sim.integrator.abs_tol);
  sim.restart_each_tick = args.has("restart-each-tick");
  DisturbanceOptions& d = sim.disturbances;
  if (args.has("wind")) d.wind_w_mps = args.vec3("wind");
  d.gust_intensity_mps = args.num("gust-intensity", 0.0);
  d.gust_time_constant_s = args.num("gust-time-constant", d.gust_time_constant_s);
  d.controller_mass_ratio = args.num("mass-ratio", 1.0);
  d.controller_inertia_ratio = args.num("inertia-ratio", 1.0);
  d.position_noise_m = args.num("position-noise", 0.0);
  d.velocity_noise_mps = args.num("velocity-noise", 0.0);
  d.attitude_noise_rad = args.num("attitude-noise", 0.0);
  d.rate_noise_radps = args.num("rate-noise", 0.0);
  d.seed = seed;
  QuadrotorParams plant;
  plant.motor_time_constant_s = args.num("motor-time-constant", 0.0);
  ControllerOptions ctl;
  ctl.paper_exact = args.has("paper-controller");
  ctl.observer_bandwidth_radps = args.num("observer-bandwidth", ctl.observer_bandwidth_radps);
  MapKind kind = MapKind::Airborne;
  asUsage([&] {
    if (args.has("map-kind")) kind = parseMapKind(args.str("map-kind"), "--map-kind");
    sim.validate();
    plant.validate();
    ctl.validate();
  });
  const double body_radius_m = args.num("body-radius", plant.arm_length_m + PowerModel{}.rotor_radius_m);
  if (!(body_radius_m >= 0.0) || body_radius_m > 100.0)
    throw UsageError("--body-radius: '" + args.str("body-radius") + "' must be in [0, 100] m");
  const std::optional<double> battery_wh = args.optNum("battery-wh");
  if (battery_wh && !(*battery_wh > 0.0))
    throw UsageError("--battery-wh: '" + args.str("battery-wh") + "' must be > 0");
  std::optional<double> safe_dist = args.optNum("safe-dist");
  if (safe_dist && !(*safe_dist > 0.0)) throw UsageError("--safe-dist: must be positive, got " + args.str("safe-dist"));
  if (!args.has("map") && (args.has("safe-dist") || args.has("map-kind")))
    throw UsageError("--safe-dist and --map-kind need --map");
  if (!args.has("map")) rejectMapReadFlags(args, "needs --map");

  // Bounds, checked before anything is simulated or allocated (docs/flight.md "Bounds"): no
  // multirotor flies two hours on a charge, and the log must fit in memory.
  if (sim.settle_time_s > kMaxFlightS)
    throw UsageError("--settle-time: " + args.str("settle-time") + " s is above the " + formatNumber(kMaxFlightS) +
                     " s a flight may last");
  if (sim.controller_rate_hz > kMaxRateHz)
    throw UsageError("--rate: " + args.str("rate") + " Hz is above " + formatNumber(kMaxRateHz) + " Hz");

  // ---- trajectory (IoError -> exit 3)
  const auto t_all = std::chrono::steady_clock::now();
  std::vector<FlatState> samples = withOrigin(args, "trajectory", [&] { return readTrajectoryCsv(traj_path); });
  const std::size_t rows = samples.size();
  // The corridor of --crop-margin: the trajectory's samples (file frame).
  std::vector<Vec3> corridor;
  for (const FlatState& f : samples) corridor.push_back(f.p_w_m);
  const MapReadOptions read_options = args.has("map") ? parseMapReadOptions(args, corridor, false) : MapReadOptions{};
  const SampledTrajectory reference(std::move(samples));
  {
    const double span_s = reference.endTime() - reference.startTime();
    const double flight_s = span_s + sim.settle_time_s;
    if (flight_s > kMaxFlightS)
      throw IoError(traj_path + ": t_s spans " + formatNumber(span_s) + " s (" + formatNumber(reference.startTime()) +
                    " to " + formatNumber(reference.endTime()) + "): with --settle-time " +
                    formatNumber(sim.settle_time_s) + " s the flight would last " + formatNumber(flight_s) +
                    " s, more than the " + formatNumber(kMaxFlightS) + " s bound (t_s is in seconds: milliseconds?)");
    const double log_rows = flight_s * sim.controller_rate_hz / sim.log_every_n_ticks;
    if (log_rows > kMaxLogRows)
      throw UsageError("--log-rate: " + formatNumber(sim.controller_rate_hz / sim.log_every_n_ticks) + " Hz over " +
                       formatNumber(flight_s) + " s is " + formatNumber(std::ceil(log_rows)) +
                       " flight.csv rows, more than " + formatNumber(kMaxLogRows) + ": lower --log-rate");
  }

  // The plan's --map-offset: given, else the plan.json beside the trajectory's (a mission plan's
  // trajectory.csv is in the frame after the offset, so the map must be too).
  std::optional<Vec3> map_offset;
  std::string map_offset_from;
  if (args.has("map-offset")) {
    if (!args.has("map")) throw UsageError("--map-offset needs --map");
    map_offset = args.vec3("map-offset");
    map_offset_from = "--map-offset";
  } else if (args.has("map")) {
    const std::string plan_dir = fs::path(traj_path).parent_path().string();
    map_offset = planFolderMapOffset(plan_dir);
    if (map_offset) map_offset_from = (fs::path(plan_dir.empty() ? "." : plan_dir) / out::kPlanJson).string();
  }

  // ---- map (optional), loaded before flying so a bad map fails fast
  MapPtr map;
  CheckerPtr checker;
  double load_s = 0.0;
  std::optional<MapAnalysis> analysis;
  Json map_json;  // flight.json's "map" (null without --map): what was read, as plan.json records it
  if (args.has("map")) {
    const auto t0 = std::chrono::steady_clock::now();
    RawCloud file_info;
    map = withOrigin(args, "map", [&] {
      return loadMapViewsWithOffset(mapPaths(args), {}, read_options, map_offset, &file_info).cleaned;
    });
    AnalysisOptions aopt;
    aopt.coordinate_step_m = file_info.coordinate_step_m;
    aopt.map_kind = kind;
    aopt.seed = seed;
    if (safe_dist) aopt.safe_distance_m = *safe_dist;
    analysis = analyzeMap(*map, aopt);
    if (!analysis->ok) {
      std::cerr << "torrt_fly: error: map " << map->source()
                << " is unusable for the clearance report: " << analysis->failure << "\n";
      return kExitMapUnusable;
    }
    // With a crop the C-space (and the known footprint below) is the crop's planning box.
    const std::optional<Json> crop_json = restrictToCrop(*analysis, *map, read_options, corridor);
    map_json = toJson(*map, kind, file_info.format);
    setMapFrame(map_json, &file_info);
    if (crop_json) map_json.set("crop", *crop_json);
    if (map_offset) {
      map_json.set("map_offset_m", vecJson(*map_offset));
      map_json.set("map_offset_from", map_offset_from);
    }
    checker = makeKdTreeChecker(map, checkerOptions(*analysis));
    load_s = secondsSince(t0);
  }

  // ---- fly
  const auto t_sim = std::chrono::steady_clock::now();
  const SimResult res = simulateFlight(plant, ctl, reference, sim);
  const double sim_wall_s = secondsSince(t_sim);
  const double flight_time_s = res.time_reached_s - reference.startTime();

  // ---- clearance of the flown path (local map frame): the exact distance of the flown polyline
  // from the map under its rule, and where it is closest.
  Json clearance;  // null without --map
  std::string status = toString(res.status);
  std::string message = res.message;
  ExitCode failure = res.ok() ? kExitOk : kExitNoResult;
  auto fail = [&](ExitCode code, const std::string& name, const std::string& why) {
    if (failure != kExitOk) return;  // the first failure found is the one reported
    failure = code;
    status = name;
    message = why;
  };
  double min_clearance_m = 0.0;
  bool flown_known = false;
  if (checker) {
    const Aabb& cspace = checker->cspace();
    Aabb box = map->bounds();  // the known footprint: the scan's, within the crop's planning box
    if (!read_options.crop.empty()) {
      box.min_m.x() = std::max(box.min_m.x(), cspace.min_m.x());
      box.min_m.y() = std::max(box.min_m.y(), cspace.min_m.y());
      box.max_m.x() = std::min(box.max_m.x(), cspace.max_m.x());
      box.max_m.y() = std::min(box.max_m.y(), cspace.max_m.y());
    }
    const FlownPath fp = flownPath(res.log, -map->offset(), box, cspace.max_m.z());
    // Inside the footprint the scan's holes are unknown too (collision/coverage.hpp, the rule
    // torrt_plan keeps out): a sample there has no measured clearance either.
    const CoverageReport coverage = findCoverageHoles(map->points());
    const auto inHole = [&](const Vec3& q) {
      if (q.x() < box.min_m.x() || q.x() > box.max_m.x() || q.y() < box.min_m.y() || q.y() > box.max_m.y())
        return false;
      for (const Aabb& h : coverage.holes)
        if (q.x() >= h.min_m.x() && q.x() <= h.max_m.x() && q.y() >= h.min_m.y() && q.y() <= h.max_m.y()) return true;
      return false;
    };
    std::size_t in_holes = 0, planned_in_holes = 0;
    for (const Vec3& q : fp.flown) in_holes += inHole(q) ? 1 : 0;
    for (const Vec3& q : fp.planned) planned_in_holes += inHole(q) ? 1 : 0;
    const std::size_t outside_map = fp.samples_outside_map + in_holes;
    Aabb region = cspace;
    region.extend(fp.flown_box);
    region.extend(fp.planned_box);
    const ClearanceIndex truth(*map, kind, region);
    const FlownClearance measured = measureFlight(truth, fp.flown, fp.t_s);
    const PathClearance& c = measured.flown;
    const PathClearance cp = truth.path(fp.planned);
    min_clearance_m = c.clearance_m;
    const double at_t = measured.t_s;
    const double s_m = checker->safeDistance();
    // A figure is written only where it was measured: a flown sample beyond the known footprint
    // has no clearance, and one with no point within the index's reach has only a lower bound.
    const auto inside = [&](const Aabb& b) {
      return b.min_m.x() >= box.min_m.x() && b.max_m.x() <= box.max_m.x() && b.min_m.y() >= box.min_m.y() &&
             b.max_m.y() <= box.max_m.y();
    };
    flown_known = outside_map == 0 && !c.capped;
    const bool planned_known = inside(fp.planned_box) && planned_in_holes == 0 && !cp.capped;
    clearance = Json::object();
    clearance.set("map", map->source());
    clearance.set("map_kind", toString(kind));
    clearance.set("safe_distance_m", s_m);
    clearance.set("body_radius_m", body_radius_m);
    clearance.set("min_clearance_m", flown_known ? Json(c.clearance_m) : Json());
    clearance.set("min_clearance_t_s", flown_known ? Json(at_t) : Json());
    clearance.set("min_clearance_at_m", flown_known ? vecJson(map->toFile(c.at)) : Json());
    clearance.set("planned_min_clearance_m", planned_known ? Json(cp.clearance_m) : Json());
    if (!flown_known || !planned_known)
      clearance.set("unmeasured", std::string(outside_map > 0 ? "flown samples outside the known footprint; " : "") +
                                      (c.capped || cp.capped ? "no map point within 100 m; " : "") +
                                      "a clearance that was not measured is null");
    // A measured sample closer than S or the body radius is a violation whatever the rest.
    clearance.set("margin_violated", c.clearance_m < s_m ? Json(true) : flown_known ? Json(false) : Json());
    clearance.set("collided", c.clearance_m < body_radius_m ? Json(true) : flown_known ? Json(false) : Json());
    clearance.set("samples_outside_map", outside_map);
    clearance.set("samples_in_holes", in_holes);
    clearance.set("samples_above_ceiling", fp.samples_above_ceiling);
    clearance.set("max_above_ceiling_m", fp.max_above_ceiling_m);
    clearance.set("method", "exact distance of the flown polyline (logged samples) under the map's rule");
    if (outside_map > 0)
      fail(kExitOutsideKnownMap, "outside_known_map",
           std::to_string(outside_map) + " flown samples are outside the scanned map's footprint" +
               (in_holes > 0 ? " or in its holes (" + std::to_string(in_holes) + ")" : std::string()) +
               (read_options.crop.empty() ? "" : " or the crop's planning box") + ": their clearance is unknown");
    if (c.clearance_m < body_radius_m)
      fail(kExitCollided, "collided",
           "the flown path came within " + formatNumber(c.clearance_m) + " m of the map, inside the body radius " +
               formatNumber(body_radius_m) + " m, at t = " + formatNumber(at_t) + " s");
    if (c.clearance_m < s_m)
      fail(kExitMarginViolated, "margin_violated",
           "the flown path came within " + formatNumber(c.clearance_m) +
               " m of the map, closer than the safe distance " + formatNumber(s_m) +
               " m, at t = " + formatNumber(at_t) + " s");
  }

  // ---- energy (momentum-theory rotor power over the logged rotor thrusts)
  const PowerModel power;
  const EnergyUse energy = flightEnergy(power, res.log);
  Json ej = Json::object()
                .set("energy_Wh", energy.energy_Wh)
                .set("mean_power_W", energy.mean_power_W)
                .set("peak_power_W", energy.peak_power_W)
                .set("model", toJson(power));
  if (battery_wh) {
    ej.set("battery_Wh", *battery_wh);
    ej.set("charge_left_Wh", chargeLeftWh(*battery_wh, energy));
    if (chargeLeftWh(*battery_wh, energy) < 0.0)
      fail(kExitBatteryExhausted, "battery_exhausted",
           "the flight needs " + formatNumber(energy.energy_Wh) + " Wh, more than the battery's " +
               formatNumber(*battery_wh) + " Wh");
  }

  // ---- outputs
  Json j = Json::object();
  j.set("torrt_version", "0.1.0");
  j.set("status", status);
  j.set("message", message);
  Json traj = Json::object();
  traj.set("file", traj_path);
  traj.set("rows", rows);
  traj.set("start_time_s", reference.startTime());
  traj.set("end_time_s", reference.endTime());
  traj.set("duration_s", reference.endTime() - reference.startTime());
  traj.set("start_m", vecJson(reference.evaluate(reference.startTime()).p_w_m));
  traj.set("end_m", vecJson(reference.evaluate(reference.endTime()).p_w_m));
  j.set("trajectory", traj);

  Json p = Json::object();
  p.set("seed", seed);
  p.set("log_rate_hz", log_rate_hz);
  p.set("simulation", toJson(sim));
  p.set("vehicle", toJson(plant));
  p.set("controller", toJson(ctl));
  p.set("disturbances", toJson(d));
  p.set("command_line", givenJson(args));
  j.set("parameters", p);

  Json s = Json::object();
  s.set("status", toString(res.status));
  s.set("time_reached_s", res.time_reached_s);
  s.set("flight_time_s", flight_time_s);
  s.set("integrator_steps", res.integrator_steps);
  s.set("rhs_evaluations", res.rhs_evaluations);
  j.set("simulation", s);
  j.set("metrics", toJson(res.metrics));
  j.set("map", map_json);
  j.set("clearance", clearance);
  j.set("energy", ej);
  Json files = Json::array();
  files.push(out::kFlightCsv);
  files.push(out::kFlightJson);

  OutputSet outputs(out_dir);
  outputs.add(out::kFlightCsv, flightCsv(res));
  const std::vector<std::string> listed = outputNames("torrt_fly");
  // The map the page and the plots draw: --map, else the plan folder's (display only, docs/viewer.md).
  MapPtr view_map = map;
  double view_s = checker ? checker->safeDistance() : 0.0;
  std::vector<SceneHtmlStat> page_stats = {{"status", status}, {"map", map ? map->source() : std::string()}};
  if (!map) {
    const PlanFolderMap pm = planFolderMap(fs::path(traj_path).parent_path().string());
    view_map = pm.map;
    view_s = pm.safe_distance_m;
    page_stats.back().value = pm.note;
  }
  for (auto& [name, content] : flightPlots(res, view_map.get(), view_s)) {
    if (std::find(listed.begin(), listed.end(), name) == listed.end())
      throw std::logic_error("flightPlots wrote " + name + ", which common/outputs.hpp does not list");
    files.push(name);
    outputs.add(name, std::move(content));
  }
  if (checker)
    page_stats.push_back({"flown min clearance",
                          (flown_known ? fixed2(min_clearance_m, " m") : std::string("unknown")) + " (S " +
                              fixed2(checker->safeDistance(), " m") + ", body " + fixed2(body_radius_m, " m") + ")"});
  outputs.add(out::kFlightHtml, flightSceneHtml(res, view_map.get(), "torrt_fly: " + traj_path, page_stats));
  files.push(out::kFlightHtml);
  j.set("outputs", files);
  // Wall-clock numbers differ run to run: they live in this object only (last), so everything
  // else is byte-identical for the same inputs and seed.
  Json timing = Json::object();
  timing.set("map_load_s", load_s);
  timing.set("simulation_wall_s", sim_wall_s);
  timing.set("real_time_factor", sim_wall_s > 0.0 ? flight_time_s / sim_wall_s : 0.0);
  timing.set("total_wall_s", secondsSince(t_all));
  j.set("timing", timing);
  outputs.add(out::kFlightJson, j.dump());
  const std::vector<std::string> written = outputs.names();
  outputs.commit();
  // A flight replaces the flight files only: the plan it flew stays beside it.
  removeStaleOutputs(out_dir, {"torrt_fly"}, written);

  if (!quiet) {
    std::printf("%s: %s\n", status.c_str(), message.c_str());
    std::printf("  tracking error rms %.3f m, max %.3f m, final %.3f m; max tilt %.1f deg, max thrust %.2f N\n",
                res.metrics.rms_position_error_m, res.metrics.max_position_error_m, res.metrics.final_position_error_m,
                res.metrics.max_tilt_rad * 180.0 / kPi, res.metrics.max_thrust_N);
    std::printf("  flew %.2f s in %.3f s wall (%.0fx real time)\n", flight_time_s, sim_wall_s,
                sim_wall_s > 0.0 ? flight_time_s / sim_wall_s : 0.0);
    if (checker) {
      if (flown_known)
        std::printf("  flown min clearance %.3f m (exact) vs safe distance %.3f m, body radius %.3f m%s\n",
                    min_clearance_m, checker->safeDistance(), body_radius_m,
                    failure != kExitOk ? (" -> " + status).c_str() : "");
      else
        std::printf("  flown min clearance unknown (not measured everywhere) vs safe distance %.3f m%s\n",
                    checker->safeDistance(), failure != kExitOk ? (" -> " + status).c_str() : "");
    }
    std::cout << "wrote " << wroteLine(out_dir, listed) << "\n";
  }
  if (failure != kExitOk) {
    std::cerr << "torrt_fly: flight failed: " << status << ": " << message << "\n";
    return failure;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return runMain("torrt_fly", run, argc, argv); }
