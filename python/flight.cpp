// The Python bindings' flights: fly() as torrt_fly runs it (the clearance of the flown path
// against a map, the energy, torrt_fly's status), and flight_check() as torrt_plan's
// --wind-envelope runs it.
#include "bindings.hpp"

#include <cmath>

namespace torrt_py {
namespace {
/// A number as text, "inf" / "nan" included (formatNumber writes JSON's null for those).
std::string numText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return formatNumber(v);
}
}  // namespace

PyFlight flyPy(const py::object& traj, const py::object& wind, double gust_intensity, double gust_time_constant,
               const py::object& seed_obj, double rate, double log_rate, double settle_time,
               const std::string& integrator, double rtol, double atol, bool restart_each_tick,
               double motor_time_constant, double mass_ratio, double inertia_ratio, double position_noise,
               double velocity_noise, double attitude_noise, double rate_noise, bool paper_controller, const PyMap* map,
               std::optional<double> safe_distance, std::optional<double> body_radius,
               std::optional<double> battery_wh) {
  const std::uint64_t seed = u64Arg(seed_obj, "seed");
  SimOptions sim;
  sim.controller_rate_hz = rate;
  if (!(log_rate > 0.0) || !std::isfinite(log_rate))
    throw InvalidArgument("log_rate: must be a finite number > 0, got " + numText(log_rate));
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw InvalidArgument("rate: must be a finite number > 0, got " + numText(rate));
  sim.log_every_n_ticks = std::max(1, static_cast<int>(std::lround(rate / log_rate)));
  sim.settle_time_s = settle_time;
  sim.integrator.method = parseIntegratorMethod(integrator, "integrator");
  sim.integrator.rel_tol = rtol;
  sim.integrator.abs_tol = atol;
  sim.restart_each_tick = restart_each_tick;
  DisturbanceOptions& d = sim.disturbances;
  d.wind_w_mps = toVec3(wind, "wind");
  d.gust_intensity_mps = gust_intensity;
  d.gust_time_constant_s = gust_time_constant;
  d.controller_mass_ratio = mass_ratio;
  d.controller_inertia_ratio = inertia_ratio;
  d.position_noise_m = position_noise;
  d.velocity_noise_mps = velocity_noise;
  d.attitude_noise_rad = attitude_noise;
  d.rate_noise_radps = rate_noise;
  d.seed = seed;
  QuadrotorParams plant;
  plant.motor_time_constant_s = motor_time_constant;
  ControllerOptions ctl;
  ctl.paper_exact = paper_controller;
  sim.validate();
  plant.validate();
  ctl.validate();
  const double body_radius_m = body_radius.value_or(plant.arm_length_m + PowerModel{}.rotor_radius_m);
  if (!(body_radius_m >= 0.0) || body_radius_m > 100.0)
    throw InvalidArgument("body_radius: '" + numText(body_radius_m) + "' must be in [0, 100] m");
  if (battery_wh && !(*battery_wh > 0.0 && std::isfinite(*battery_wh)))
    throw InvalidArgument("battery_wh: '" + numText(*battery_wh) + "' must be a finite number > 0 [Wh]");
  if (safe_distance && !(*safe_distance > 0.0 && std::isfinite(*safe_distance)))
    throw InvalidArgument("safe_distance: must be a finite number > 0, got " + numText(*safe_distance));
  if (!map && (safe_distance || body_radius)) throw InvalidArgument("safe_distance and body_radius need map");

  PyFlight out;
  out.battery_wh = battery_wh;
  std::unique_ptr<TrajectoryReference> ref;
  if (py::isinstance<PyTrajectory>(traj)) {
    const PyTrajectory& t = traj.cast<const PyTrajectory&>();
    if (t.result.trajectory.empty())
      throw InvalidArgument("trajectory: empty (smoothing status " + toString(t.result.status) + ")");
    ref = std::make_unique<PolynomialReference>(t.result.trajectory);  // the map's local frame
    out.offset = t.context->map.map->offset();
  } else {
    const DoubleArray a = asDoubleArray(traj);
    if (!a || a.ndim() != 2 || a.shape(1) < static_cast<py::ssize_t>(kTrajectoryCsvRequiredColumns) ||
        a.shape(1) > static_cast<py::ssize_t>(kTrajectoryCsvColumnCount))
      throw InvalidArgument("trajectory: expected a Trajectory or a (T, 10..12) array in the trajectory.csv columns");
    const auto r = a.unchecked<2>();
    std::vector<FlatState> rows(static_cast<std::size_t>(r.shape(0)));
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
      for (py::ssize_t c = 0; c < r.shape(1); ++c)
        trajectoryCsvField(rows[static_cast<std::size_t>(i)], static_cast<std::size_t>(c)) = r(i, c);
    ref = std::make_unique<SampledTrajectory>(std::move(rows));  // validates: InvalidArgument
  }
  out.start_time_s = ref->startTime();
  // The map (optional), analysed before flying so a bad map fails fast, as in torrt_fly.
  CheckerPtr checker;
  if (map) {
    AnalysisOptions ap;
    ap.seed = seed;
    ap.safe_distance_m = safe_distance;
    PyAnalysis an = runAnalysis(*map, ap);
    if (!an.a.ok)
      throw MapUnusable("map " + map->map->source() + " is unusable for the clearance report: " + an.a.failure);
    checker = makeChecker(*map, an);
  }
  py::gil_scoped_release release;
  out.result = simulateFlight(plant, ctl, *ref, sim);
  out.energy = flightEnergy(PowerModel{}, out.result.log);

  // torrt_fly's status: the simulation's failure, else the first of outside_known_map, collided,
  // margin_violated, battery_exhausted that holds.
  out.status = toString(out.result.status);
  out.message = out.result.message;
  bool failed = !out.result.ok();
  auto fail = [&](const std::string& name, const std::string& why) {
    if (failed) return;
    failed = true;
    out.status = name;
    out.message = why;
  };
  if (checker && !out.result.log.empty()) {
    const PointCloudMap& pm = *map->views.as_read;   // clearances against the points as read
    const Vec3 to_local = out.offset - pm.offset();  // log frame -> the map's local frame
    FlightClearance fc;
    const Aabb& cspace = checker->cspace();
    const FlownPath fp = flownPath(out.result.log, to_local, pm.bounds(), cspace.max_m.z());
    fc.samples_outside_map = fp.samples_outside_map;
    fc.samples_above_ceiling = fp.samples_above_ceiling;
    Aabb region = cspace;
    region.extend(fp.flown_box);
    region.extend(fp.planned_box);
    const ClearanceIndex truth(pm, map->kind, region);
    const FlownClearance measured = measureFlight(truth, fp.flown, fp.t_s);
    const PathClearance& c = measured.flown;
    fc.safe_distance_m = checker->safeDistance();
    fc.body_radius_m = body_radius_m;
    fc.min_clearance_m = c.clearance_m;
    fc.min_clearance_t_s = measured.t_s;
    fc.min_clearance_at = pm.toFile(c.at);
    fc.planned_min_clearance_m = truth.path(fp.planned).clearance_m;
    const double s_m = fc.safe_distance_m, at_t = fc.min_clearance_t_s;
    if (fc.samples_outside_map > 0)
      fail("outside_known_map",
           std::to_string(fc.samples_outside_map) +
               " flown samples are outside the scanned map's footprint: their clearance is unknown");
    if (c.clearance_m < body_radius_m)
      fail("collided", "the flown path came within " + formatNumber(c.clearance_m) +
                           " m of the map, inside the body radius " + formatNumber(body_radius_m) +
                           " m, at t = " + formatNumber(at_t) + " s");
    if (c.clearance_m < s_m)
      fail("margin_violated", "the flown path came within " + formatNumber(c.clearance_m) +
                                  " m of the map, closer than the safe distance " + formatNumber(s_m) +
                                  " m, at t = " + formatNumber(at_t) + " s");
    out.clearance = fc;
  }
  if (battery_wh && chargeLeftWh(*battery_wh, out.energy) < 0.0)
    fail("battery_exhausted", "the flight needs " + formatNumber(out.energy.energy_Wh) +
                                  " Wh, more than the battery's " + formatNumber(*battery_wh) + " Wh");
  return out;
}

PyFlightCheck flightCheckPy(const PyTrajectory& traj, double wind_envelope, std::optional<double> gust_intensity,
                            const py::object& directions_obj, const py::object& seeds_obj, const py::object& seed_obj) {
  if (!traj.plan)
    throw InvalidArgument(
        "trajectory: a flight check re-plans, so it needs a trajectory smoothed from a PlanResult "
        "(torrt.smooth(map, plan))");
  if (traj.result.trajectory.empty())
    throw InvalidArgument("trajectory: empty (smoothing status " + toString(traj.result.status) + ")");
  PyFlightCheck out;
  WindEnvelope& e = out.options.envelope;
  e.wind_mps = wind_envelope;
  e.gust_intensity_mps = gust_intensity.value_or(0.3 * wind_envelope);
  const std::uint64_t dirs = u64Arg(directions_obj, "envelope_directions"), seeds = u64Arg(seeds_obj, "envelope_seeds");
  if (dirs < 1 || dirs > 360)
    throw InvalidArgument("envelope_directions: '" + std::to_string(dirs) + "' must be in [1, 360]");
  if (seeds < 1 || seeds > 100)
    throw InvalidArgument("envelope_seeds: '" + std::to_string(seeds) + "' must be in [1, 100]");
  e.directions = static_cast<int>(dirs);
  e.seeds_per_direction = static_cast<int>(seeds);
  e.seed = seed_obj.is_none() ? traj.plan->result.seed : u64Arg(seed_obj, "seed");
  out.options.model.sample_rate_hz = traj.options.sample_rate_hz;
  out.options.validate();
  const PlanContext& ctx = *traj.context;
  out.plan = *traj.plan;
  out.trajectory = traj;
  py::gil_scoped_release release;
  out.result =
      flightCheck(traj.plan->result, traj.result, ctx.checker, *ctx.map.map, traj.plan->rrt, traj.options, out.options);
  if (out.result.margin_m > 0.0) {  // re-planned: the returned path and trajectory, as torrt_plan writes them
    out.plan.result = out.result.plan;
    finishPlan(out.plan);
    out.trajectory.result = out.result.smoothing;
    out.trajectory.plan = out.plan;
    finishTrajectory(out.trajectory);
  }
  return out;
}

}  // namespace torrt_py
