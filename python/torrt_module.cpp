// torrt._torrt: the Python bindings of the pipeline torrt_plan and torrt_fly run
// (load / analyse / plan / smooth / fly), over the public C++ API only. The package torrt
// (python/torrt/__init__.py) re-exports everything; docs/python.md is the user's guide.
//
// Frames: every coordinate in and out is in the map file's frame [m]; maps with a local offset
// (UTM) are converted here, as torrt_plan does. The GIL is released while the library works.
#include "torrt/torrt.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace torrt;

namespace {

// ---- exceptions ---------------------------------------------------------------------------
// Python classes created at import; the translator maps the C++ hierarchy onto them.
PyObject* g_error = nullptr;
PyObject* g_invalid_argument = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_map_error = nullptr;
PyObject* g_map_unusable = nullptr;
PyObject* g_internal_error = nullptr;

/// Raised by the bindings themselves (map unusable, internal checks).
struct MapUnusable : MapError {
  using MapError::MapError;
};
struct InternalError : Error {
  using Error::Error;
};

PyObject* makeException(py::module_& m, const char* name, const py::tuple& bases, const char* doc) {
  py::dict ns;
  ns["__doc__"] = doc;
  ns["__module__"] = "torrt";
  py::object type = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyType_Type));
  py::object cls = type(name, bases, ns);
  m.attr(name) = cls;
  return cls.release().ptr();  // kept for the life of the interpreter
}

// ---- conversions --------------------------------------------------------------------------
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

Vec3 toVec3(const py::object& obj, const char* name) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(obj);
  } catch (const py::error_already_set&) {
    a = DoubleArray();
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw InvalidArgument(std::string(name) + ": expected 3 numbers (x, y, z) [m], got " +
                          py::str(obj).cast<std::string>());
  const Vec3 v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite()) throw InvalidArgument(std::string(name) + ": " + formatVec(v) + " is not finite");
  return v;
}

py::array_t<double> pathArray(const Path& path, const Vec3& offset) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(3)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec3 q = path[i] + offset;
    for (int c = 0; c < 3; ++c) w(static_cast<py::ssize_t>(i), c) = q[c];
  }
  return out;
}

py::array_t<double> vecArray(const Vec3& v) {
  py::array_t<double> out(3);
  auto w = out.mutable_unchecked<1>();
  for (int c = 0; c < 3; ++c) w(c) = v[c];
  return out;
}

/// (2, 3): row 0 the minimum corner, row 1 the maximum corner, file frame.
py::array_t<double> boxArray(const Aabb& box, const Vec3& offset) {
  return pathArray(Path{box.min_m, box.max_m}, offset);
}

/// (N, 3) file-frame points -> the map's local frame.
Path pathFromArray(const py::object& obj, const char* name, const Vec3& offset) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(obj);
  } catch (const py::error_already_set&) {
    a = DoubleArray();
  }
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw InvalidArgument(std::string(name) + ": expected an (N, 3) array of points [m]");
  auto r = a.unchecked<2>();
  Path path;
  path.reserve(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    const Vec3 p(r(i, 0), r(i, 1), r(i, 2));
    if (!p.allFinite())
      throw InvalidArgument(std::string(name) + ": row " + std::to_string(i) + " " + formatVec(p) + " is not finite");
    path.push_back(p - offset);
  }
  return path;
}

/// A non-negative integer keyword (seeds, budgets) as torrt_plan's u64 flags take it: a negative,
/// fractional or too large value is an InvalidArgument naming the keyword, not a TypeError.
std::uint64_t u64Arg(const py::object& v, const char* name) {
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
    throw InvalidArgument(std::string(name) + ": expected a non-negative integer, got " +
                          py::repr(v).cast<std::string>());
  const unsigned long long x = PyLong_AsUnsignedLongLong(v.ptr());
  if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw InvalidArgument(std::string(name) + ": '" + py::str(v).cast<std::string>() + "' must be in [0, 2^64)");
  }
  return static_cast<std::uint64_t>(x);
}

// ---- the Python-side objects --------------------------------------------------------------
struct PyMap {
  /// The scan as read, certified against and cleaned (MapViews, as torrt_plan keeps them): the
  /// analysis reads `map` (= views.cleaned), the checker certifies against views.certified with
  /// S + views.inflation_m, and every clearance reported is against views.as_read.
  MapViews views;
  MapPtr map;
  MapKind kind = MapKind::Airborne;
  std::string format;
  RawCloud info;  ///< what the file said about itself (no points)
};

struct AnalysisParams {
  std::uint64_t seed = 1;
  std::optional<double> step_size, safe_distance, ceiling;
  double safe_ratio = 0.6;
  double min_density = 0.25;
};

AnalysisOptions analysisOptions(const PyMap& m, const AnalysisParams& p) {
  AnalysisOptions a;
  a.map_kind = m.kind;
  a.seed = p.seed;
  a.step_size_m = p.step_size;
  a.safe_distance_m = p.safe_distance;
  a.safe_ratio = p.safe_ratio;
  a.ceiling_m = p.ceiling;
  a.min_density_ptsm2 = p.min_density;
  a.validate();
  // The checks torrt_plan makes of parameters that only make sense relative to the map.
  const PointCloudMap& map = *m.map;
  const double diag = map.bounds().size().norm();
  if (a.step_size_m && *a.step_size_m > diag)
    throw InvalidArgument("step_size: " + formatNumber(*a.step_size_m) + " m is larger than the map (diagonal " +
                          std::to_string(static_cast<long>(std::ceil(diag))) + " m)");
  if (a.safe_distance_m && *a.safe_distance_m > 0.5 * diag)
    throw InvalidArgument("safe_distance: " + formatNumber(*a.safe_distance_m) +
                          " m is more than half the map's diagonal");
  if (a.ceiling_m && *a.ceiling_m > map.toFile(map.bounds().max_m).z() + 1000.0)
    throw InvalidArgument("ceiling: " + formatNumber(*a.ceiling_m) +
                          " m is more than 1000 m above the highest point of the map");
  return a;
}

struct PyAnalysis {
  MapAnalysis a;
  AnalysisOptions options;
  Vec3 offset{Vec3::Zero()};
};

PyAnalysis runAnalysis(const PyMap& m, const AnalysisParams& p) {
  PyAnalysis out;
  out.options = analysisOptions(m, p);
  out.offset = m.map->offset();
  py::gil_scoped_release release;
  out.a = analyzeMap(*m.map, out.options);
  return out;
}

/// The analysis and checker a plan ran with, for smooth() to reuse.
struct PlanContext {
  PyMap map;
  PyAnalysis analysis;
  CheckerPtr checker;
};

CheckerPtr makeChecker(const PyMap& m, const PyAnalysis& an) {
  if (!an.a.ok) throw MapUnusable("map " + m.map->source() + " is unusable: " + an.a.failure);
  py::gil_scoped_release release;
  CheckerOptions options = checkerOptions(an.a);
  options.safe_distance_m += m.views.inflation_m;
  return makeKdTreeChecker(m.views.certified, options);
}

struct PyPlan {
  std::shared_ptr<PlanContext> context;
  RrtOptions rrt;  ///< what the plan ran with (a flight check re-plans with it)
  PlanResult result;
  Vec3 start_file{Vec3::Zero()}, goal_file{Vec3::Zero()};
  PathClearance truth;
  bool has_truth = false;
};

struct PyTrajectory {
  std::shared_ptr<PlanContext> context;
  std::optional<PyPlan> plan;  ///< the plan it smooths, when smooth() was given one
  SmoothingResult result;
  SmoothingOptions options;
  TrajectoryClearance truth;
  PathClearance waypoint_truth;
};

struct FlightClearance {
  double safe_distance_m = 0.0;
  double body_radius_m = 0.0;
  double min_clearance_m = 0.0;
  double min_clearance_t_s = 0.0;
  Vec3 min_clearance_at{Vec3::Zero()};  ///< file frame
  double planned_min_clearance_m = 0.0;
  std::size_t samples_outside_map = 0;
  std::size_t samples_above_ceiling = 0;
};

struct PyFlight {
  SimResult result;
  EnergyUse energy;
  Vec3 offset{Vec3::Zero()};  ///< log frame -> file frame
  double start_time_s = 0.0;
  std::string status;         ///< torrt_fly's: the simulation's, or the first failure found
  std::string message;
  std::optional<FlightClearance> clearance;
  std::optional<double> battery_wh;
};

py::array_t<double> sampleArray(const PyTrajectory& t, std::optional<double> rate_hz) {
  const double rate = rate_hz ? *rate_hz : t.options.sample_rate_hz;
  if (!(rate > 0.0) || !std::isfinite(rate) || rate > 10000.0)
    throw InvalidArgument("rate_hz: must be in (0, 10000], got " + formatNumber(rate));
  std::vector<FlatState> samples;
  {
    py::gil_scoped_release release;
    if (!t.result.trajectory.empty()) samples = t.result.trajectory.sample(1.0 / rate);
  }
  const Vec3 off = t.context->map.map->offset();
  py::array_t<double> out({static_cast<py::ssize_t>(samples.size()), static_cast<py::ssize_t>(kTrajectoryCsvColumnCount)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    FlatState s = samples[i];
    s.p_w_m += off;  // as trajectoryCsv does
    for (std::size_t c = 0; c < kTrajectoryCsvColumnCount; ++c)
      w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(c)) = trajectoryCsvField(s, c);
  }
  return out;
}

// ---- the pipeline -------------------------------------------------------------------------
/// load_map()'s and from_points()' cleaning arguments, checked.
CleaningOptions cleaningOptions(bool remove_outliers, double voxel_size, bool keep_duplicates) {
  CleaningOptions c;
  c.drop_duplicates = !keep_duplicates;
  c.remove_outliers = remove_outliers;
  c.voxel_size_m = voxel_size;
  if (!(voxel_size >= 0.0)) throw InvalidArgument("voxel_size: must be >= 0, got " + formatNumber(voxel_size));
  c.validate();
  return c;
}

PyMap loadMapPy(const std::string& path, const std::string& kind, bool remove_outliers, double voxel_size,
                bool keep_duplicates) {
  PyMap m;
  m.kind = parseMapKind(kind, "kind");
  const CleaningOptions c = cleaningOptions(remove_outliers, voxel_size, keep_duplicates);
  py::gil_scoped_release release;
  m.views = loadMapViews(path, c, &m.info);
  m.map = m.views.cleaned;
  m.format = m.info.format;
  return m;
}

PyMap fromPointsPy(const py::object& points, const std::string& kind, const std::string& name, bool remove_outliers,
                   double voxel_size, bool keep_duplicates) {
  PyMap m;
  m.kind = parseMapKind(kind, "kind");
  const CleaningOptions c = cleaningOptions(remove_outliers, voxel_size, keep_duplicates);
  DoubleArray a;
  try {
    a = DoubleArray::ensure(points);  // no copy for a C-contiguous float64 array
  } catch (const py::error_already_set&) {
    a = DoubleArray();
  }
  if (!a || a.ndim() != 2 || a.shape(1) != 3) throw InvalidArgument("points: expected an (N, 3) array of x, y, z [m]");
  const auto r = a.unchecked<2>();
  m.format = "array";
  py::gil_scoped_release release;  // `a` keeps the buffer alive
  std::vector<Vec3> pts(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) pts[static_cast<std::size_t>(i)] = Vec3(r(i, 0), r(i, 1), r(i, 2));
  m.views = makeMapViews(std::move(pts), c, name);
  m.map = m.views.cleaned;
  return m;
}

PyMap campusPy(const std::string& kind) {
  PyMap m;
  m.kind = parseMapKind(kind, "kind");
  m.format = "generated";
  py::gil_scoped_release release;
  m.map = PointCloudMap::fromPoints(generateCampus(), CleaningOptions{}, kDefaultMapName);
  m.views.as_read = m.views.certified = m.views.cleaned = m.map;
  return m;
}

/// Every edge re-certified from scratch, as torrt_plan does, then the exact clearance (no GIL needed).
void finishPlan(PyPlan& out) {
  const PlanResult& res = out.result;
  const PlanContext& ctx = *out.context;
  for (std::size_t i = 0; i + 1 < res.path.size(); ++i) {
    const SegmentCheck sc = ctx.checker->checkSegment(res.path[i], res.path[i + 1]);
    if (!sc.free)
      throw InternalError("internal error: edge " + std::to_string(i) + " failed re-certification (" +
                          toString(sc.reason) + ")");
  }
  const ClearanceIndex truth(*ctx.map.views.as_read, ctx.map.kind, ctx.checker->cspace());
  out.truth = truth.path(res.path);
  out.has_truth = true;
}

/// A smoothing result's checks and exact clearances, as torrt_plan makes them (no GIL needed).
void finishTrajectory(PyTrajectory& out) {
  const SmoothingResult& sm = out.result;
  const PlanContext& ctx = *out.context;
  if (sm.trajectory.empty()) return;  // a status (limits_unreachable, input_unsafe), as in torrt_plan
  if (!sm.certified) throw InternalError("internal error: the smoother returned an uncertified trajectory");
  for (std::size_t i = 0; i + 1 < sm.waypoints.size(); ++i)
    if (!ctx.checker->checkSegment(sm.waypoints[i], sm.waypoints[i + 1]).free)
      throw InternalError("internal error: smoothed waypoint edge " + std::to_string(i) + " failed re-certification");
  const ClearanceIndex truth(*ctx.map.views.as_read, ctx.map.kind, ctx.checker->cspace());
  out.waypoint_truth = truth.path(sm.waypoints);
  out.truth = truth.trajectory(sm.trajectory, sm.max_accel_mps2);
}

PyPlan planPy(const PyMap& m, const py::object& start_obj, const py::object& goal_obj, double goal_bias,
              std::optional<double> step_size, std::optional<double> safe_distance, double safe_ratio,
              const py::object& seed_obj, double max_time, const py::object& max_iterations_obj, bool bidirectional,
              int free_space_tries, int random_steps, std::optional<double> ceiling, double min_density) {
  PyPlan out;
  const std::uint64_t seed = u64Arg(seed_obj, "seed");
  const std::uint64_t max_iterations = u64Arg(max_iterations_obj, "max_iterations");
  out.start_file = toVec3(start_obj, "start");
  out.goal_file = toVec3(goal_obj, "goal");
  if ((out.start_file - out.goal_file).norm() < 1e-9)
    throw InvalidArgument("start and goal are the same point " + formatVec(out.start_file));
  RrtOptions ro;
  ro.goal_bias = goal_bias;
  ro.seed = seed;
  ro.max_time_s = max_time;
  ro.max_iterations = max_iterations;
  ro.bidirectional = bidirectional;
  if (free_space_tries < 0 || free_space_tries > 1000)
    throw InvalidArgument("free_space_tries: '" + std::to_string(free_space_tries) + "' must be in [0, 1000]");
  ro.free_space_tries = free_space_tries;
  if (random_steps < 0 || random_steps > 100000)
    throw InvalidArgument("random_steps: '" + std::to_string(random_steps) + "' must be in [0, 100000]");
  ro.random_steps = random_steps;
  ro.step_size_m = step_size.value_or(1.0);
  ro.validate();

  AnalysisParams ap;
  ap.seed = seed;
  ap.step_size = step_size;
  ap.safe_distance = safe_distance;
  ap.safe_ratio = safe_ratio;
  ap.ceiling = ceiling;
  ap.min_density = min_density;
  auto ctx = std::make_shared<PlanContext>();
  ctx->map = m;
  ctx->analysis = runAnalysis(m, ap);
  ctx->checker = makeChecker(m, ctx->analysis);
  out.context = ctx;
  ro.step_size_m = ctx->analysis.a.step_size_m;

  const PointCloudMap& map = *m.map;
  const Vec3 start = map.toLocal(out.start_file), goal = map.toLocal(out.goal_file);
  // Ctrl-C (SIGINT in the main thread) stops the search: the stop condition takes the GIL every
  // 256 iterations to let Python run its signal handlers, and the handler's exception is raised.
  bool interrupted = false;
  {
    std::size_t calls = 0;
    const StopCondition stop = [&]() {
      if (++calls % 256 != 0) return false;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) interrupted = true;
      return interrupted;
    };
    py::gil_scoped_release release;
    TargetRrt planner(ctx->checker, ro);
    out.result = planner.solve(start, goal, stop);
  }
  if (interrupted) throw py::error_already_set();
  const PlanResult& res = out.result;
  if (res.status == PlanStatus::InvalidStart || res.status == PlanStatus::InvalidGoal) {
    const bool s = res.status == PlanStatus::InvalidStart;
    std::string msg = describeEndpointProblem(*ctx->checker, s ? start : goal, s ? "start" : "goal");
    if (!map.offset().isZero()) msg += " (local frame; map offset " + formatVec(map.offset()) + ")";
    throw InvalidArgument(msg);
  }
  out.rrt = ro;
  if (res.solved()) {
    py::gil_scoped_release release;
    finishPlan(out);
  }
  return out;
}

PyTrajectory smoothImpl(std::shared_ptr<PlanContext> ctx, const Path& path, const std::string& smoother,
                        double max_speed, double max_accel, std::optional<double> max_vertical_speed,
                        std::optional<double> max_vertical_accel, double sample_rate, const std::string& yaw,
                        double fixed_yaw, std::uint64_t seed) {
  PyTrajectory out;
  SmoothingOptions& so = out.options;
  so.kind = parseSmootherKind(smoother, "smoother");
  so.limits.max_speed_mps = max_speed;
  so.limits.max_accel_mps2 = max_accel;
  so.limits.max_vertical_speed_mps = max_vertical_speed;
  so.limits.max_vertical_accel_mps2 = max_vertical_accel;
  so.sample_rate_hz = sample_rate;
  so.yaw_mode = parseYawMode(yaw, "yaw");
  so.fixed_yaw_rad = fixed_yaw;
  so.shortcut.seed = seed;
  so.validate();
  if (so.limits.max_speed_mps > 100.0)
    throw InvalidArgument("max_speed: " + formatNumber(max_speed) + " m/s is above 100 m/s");
  if (so.limits.max_accel_mps2 > 100.0)
    throw InvalidArgument("max_accel: " + formatNumber(max_accel) + " m/s^2 is above 100 m/s^2");
  if (path.size() < 2) throw InvalidArgument("path: needs at least 2 points, got " + std::to_string(path.size()));
  out.context = ctx;
  py::gil_scoped_release release;
  out.result = smoothPath(path, *ctx->checker, so);
  finishTrajectory(out);
  return out;
}

PyTrajectory smoothPy(const PyMap& m, const py::object& path_or_plan, const std::string& smoother, double max_speed,
                      double max_accel, std::optional<double> max_vertical_speed,
                      std::optional<double> max_vertical_accel, double sample_rate, const std::string& yaw,
                      double fixed_yaw, const py::object& seed_obj, std::optional<double> step_size,
                      std::optional<double> safe_distance, double safe_ratio, std::optional<double> ceiling,
                      double min_density) {
  std::optional<std::uint64_t> seed;
  if (!seed_obj.is_none()) seed = u64Arg(seed_obj, "seed");
  if (py::isinstance<PyPlan>(path_or_plan)) {
    const PyPlan& plan = path_or_plan.cast<const PyPlan&>();
    if (plan.context->map.map != m.map) throw InvalidArgument("path: the plan was made on another map");
    if (!plan.result.solved()) throw InvalidArgument("path: the plan is not solved (" + toString(plan.result.status) + ")");
    if (step_size || safe_distance || ceiling)
      throw InvalidArgument("step_size, safe_distance, ceiling: given with a plan, whose analysis smooth() reuses; "
                            "pass plan.path to smooth under other parameters");
    PyTrajectory t = smoothImpl(plan.context, plan.result.path, smoother, max_speed, max_accel, max_vertical_speed,
                                max_vertical_accel, sample_rate, yaw, fixed_yaw, seed.value_or(plan.result.seed));
    t.plan = plan;
    return t;
  }
  const Path path = pathFromArray(path_or_plan, "path", m.map->offset());
  AnalysisParams ap;
  ap.seed = seed.value_or(1);
  ap.step_size = step_size;
  ap.safe_distance = safe_distance;
  ap.safe_ratio = safe_ratio;
  ap.ceiling = ceiling;
  ap.min_density = min_density;
  auto ctx = std::make_shared<PlanContext>();
  ctx->map = m;
  ctx->analysis = runAnalysis(m, ap);
  ctx->checker = makeChecker(m, ctx->analysis);
  return smoothImpl(ctx, path, smoother, max_speed, max_accel, max_vertical_speed, max_vertical_accel, sample_rate,
                    yaw, fixed_yaw, ap.seed);
}

PyFlight flyPy(const py::object& traj, const py::object& wind, double gust_intensity, double gust_time_constant,
               const py::object& seed_obj, double rate, double log_rate, double settle_time, const std::string& integrator,
               double rtol, double atol, bool restart_each_tick, double motor_time_constant, double mass_ratio,
               double inertia_ratio, double position_noise, double velocity_noise, double attitude_noise,
               double rate_noise, bool paper_controller, const PyMap* map, std::optional<double> safe_distance,
               std::optional<double> body_radius, std::optional<double> battery_wh) {
  const std::uint64_t seed = u64Arg(seed_obj, "seed");
  SimOptions sim;
  sim.controller_rate_hz = rate;
  if (!(log_rate > 0.0)) throw InvalidArgument("log_rate: must be positive, got " + formatNumber(log_rate));
  if (!(rate > 0.0)) throw InvalidArgument("rate: must be positive, got " + formatNumber(rate));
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
    throw InvalidArgument("body_radius: '" + formatNumber(body_radius_m) + "' must be in [0, 100] m");
  if (battery_wh && !(*battery_wh > 0.0))
    throw InvalidArgument("battery_wh: '" + formatNumber(*battery_wh) + "' must be > 0");
  if (safe_distance && !(*safe_distance > 0.0))
    throw InvalidArgument("safe_distance: must be positive, got " + formatNumber(*safe_distance));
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
    DoubleArray a;
    try {
      a = DoubleArray::ensure(traj);
    } catch (const py::error_already_set&) {
      a = DoubleArray();
    }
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
    AnalysisParams ap;
    ap.seed = seed;
    ap.safe_distance = safe_distance;
    PyAnalysis an = runAnalysis(*map, ap);
    if (!an.a.ok)
      throw MapUnusable("map " + map->map->source() + " is unusable for the clearance report: " + an.a.failure);
    checker = makeChecker(*map, an);
  }
  py::gil_scoped_release release;
  out.result = simulateFlight(plant, ctl, *ref, sim);
  std::vector<double> log_t;
  std::vector<Eigen::Vector4d> log_f;
  for (const FlightSample& s : out.result.log) {
    log_t.push_back(s.t_s);
    log_f.push_back(s.rotor_thrust_N);
  }
  out.energy = integrateEnergy(PowerModel{}, log_t, log_f);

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
    const PointCloudMap& pm = *map->views.as_read;  // clearances against the points as read
    const Vec3 to_local = out.offset - pm.offset();  // log frame -> the map's local frame
    FlightClearance fc;
    const Aabb& cspace = checker->cspace();
    const FlownPath fp = flownPath(out.result.log, to_local, pm.bounds(), cspace.max_m.z());
    fc.samples_outside_map = fp.samples_outside_map;
    fc.samples_above_ceiling = fp.samples_above_ceiling;
    Aabb region = cspace;
    for (const Aabb* b : {&fp.flown_box, &fp.planned_box})
      if (!b->empty()) region.extend(b->min_m), region.extend(b->max_m);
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
      fail("outside_known_map", std::to_string(fc.samples_outside_map) +
                                    " flown samples are outside the scanned map's footprint: their clearance is unknown");
    if (c.clearance_m < body_radius_m)
      fail("collided", "the flown path came within " + formatNumber(c.clearance_m) + " m of the map, inside the body radius " +
                           formatNumber(body_radius_m) + " m, at t = " + formatNumber(at_t) + " s");
    if (c.clearance_m < s_m)
      fail("margin_violated", "the flown path came within " + formatNumber(c.clearance_m) +
                                  " m of the map, closer than the safe distance " + formatNumber(s_m) + " m, at t = " +
                                  formatNumber(at_t) + " s");
    out.clearance = fc;
  }
  if (battery_wh && chargeLeftWh(*battery_wh, out.energy) < 0.0)
    fail("battery_exhausted", "the flight needs " + formatNumber(out.energy.energy_Wh) + " Wh, more than the battery's " +
                                  formatNumber(*battery_wh) + " Wh");
  return out;
}

struct PyFlightCheck {
  FlightCheckResult result;
  FlightCheckOptions options;
  PyPlan plan;
  PyTrajectory trajectory;
};

PyFlightCheck flightCheckPy(const PyTrajectory& traj, double wind_envelope, std::optional<double> gust_intensity,
                            const py::object& directions_obj, const py::object& seeds_obj, const py::object& seed_obj) {
  if (!traj.plan)
    throw InvalidArgument("trajectory: a flight check re-plans, so it needs a trajectory smoothed from a PlanResult "
                          "(torrt.smooth(map, plan))");
  if (traj.result.trajectory.empty())
    throw InvalidArgument("trajectory: empty (smoothing status " + toString(traj.result.status) + ")");
  PyFlightCheck out;
  WindEnvelope& e = out.options.envelope;
  e.wind_mps = wind_envelope;
  e.gust_intensity_mps = gust_intensity.value_or(0.3 * wind_envelope);
  const std::uint64_t dirs = u64Arg(directions_obj, "envelope_directions"), seeds = u64Arg(seeds_obj, "envelope_seeds");
  if (dirs < 1 || dirs > 360) throw InvalidArgument("envelope_directions: '" + std::to_string(dirs) + "' must be in [1, 360]");
  if (seeds < 1 || seeds > 100) throw InvalidArgument("envelope_seeds: '" + std::to_string(seeds) + "' must be in [1, 100]");
  e.directions = static_cast<int>(dirs);
  e.seeds_per_direction = static_cast<int>(seeds);
  e.seed = seed_obj.is_none() ? traj.plan->result.seed : u64Arg(seed_obj, "seed");
  out.options.model.sample_rate_hz = traj.options.sample_rate_hz;
  out.options.validate();
  const PlanContext& ctx = *traj.context;
  out.plan = *traj.plan;
  out.trajectory = traj;
  py::gil_scoped_release release;
  out.result = flightCheck(traj.plan->result, traj.result, ctx.checker, *ctx.map.map, traj.plan->rrt, traj.options,
                           out.options);
  if (out.result.margin_m > 0.0) {  // re-planned: the returned path and trajectory, as torrt_plan writes them
    out.plan.result = out.result.plan;
    finishPlan(out.plan);
    out.trajectory.result = out.result.smoothing;
    out.trajectory.plan = out.plan;
    finishTrajectory(out.trajectory);
  }
  return out;
}

template <typename F>
py::array_t<double> logArray(const PyFlight& f, int cols, F&& fill) {
  const auto& log = f.result.log;
  py::array_t<double> out({static_cast<py::ssize_t>(log.size()), static_cast<py::ssize_t>(cols)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < log.size(); ++i) fill(log[i], &w(static_cast<py::ssize_t>(i), 0));
  return out;
}

py::dict cleaningDict(const CleaningReport& c) {
  py::dict d;
  d["points_read"] = c.points_read;
  d["non_finite_dropped"] = c.non_finite_dropped;
  d["duplicates_dropped"] = c.duplicates_dropped;
  d["outliers_dropped"] = c.outliers_dropped;
  d["voxel_merged"] = c.voxel_merged;
  d["points_kept"] = c.points_kept;
  return d;
}

/// A class of the package: named torrt.X (not torrt._torrt.X) in help(), reprs and signatures.
template <typename T>
py::class_<T> torrtClass(py::module_& m, const char* name, const char* doc) {
  py::class_<T> c(m, name, doc);
  c.attr("__module__") = "torrt";
  return c;
}

}  // namespace

PYBIND11_MODULE(_torrt, m) {
  m.doc() = "torrt: certified target-oriented RRT path planning on point-cloud maps (C++ bindings).";

  // ---- exceptions
  py::object runtime_error = py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  g_error = makeException(m, "Error", py::make_tuple(runtime_error),
                          "Base of every error torrt raises on purpose; the message is the CLI's one line.");
  py::object error = py::reinterpret_borrow<py::object>(g_error);
  g_invalid_argument = makeException(m, "InvalidArgument",
                                     py::make_tuple(error, py::reinterpret_borrow<py::object>(PyExc_ValueError)),
                                     "A parameter is out of its domain, or start/goal is not free "
                                     "(torrt_plan exit code 2, usage_error).");
  g_io_error = makeException(m, "IoError", py::make_tuple(error, py::reinterpret_borrow<py::object>(PyExc_OSError)),
                             "A file is missing, unreadable or malformed (exit code 3, file_error).");
  g_map_error = makeException(m, "MapError", py::make_tuple(error),
                              "The map has no usable points (exit code 3, file_error).");
  py::object map_error = py::reinterpret_borrow<py::object>(g_map_error);
  g_map_unusable = makeException(m, "MapUnusable", py::make_tuple(map_error),
                                 "The map analysis failed: density at or below min_density, or a ceiling "
                                 "below the floor (exit code 5, map_unusable).");
  g_internal_error = makeException(m, "InternalError", py::make_tuple(error),
                                   "A result failed its re-verification: a bug, please report (exit code 1).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetString(g_invalid_argument, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io_error, e.what());
    } catch (const MapUnusable& e) {
      PyErr_SetString(g_map_unusable, e.what());
    } catch (const MapError& e) {
      PyErr_SetString(g_map_error, e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(g_internal_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });

  // ---- Map
  torrtClass<PyMap>(m, "Map",
                    "A cleaned point-cloud map with its kd-tree. Immutable: every method is safe to call from "
                    "several threads at once. Coordinates are the file's frame, metres.")
      .def_static("from_points", &fromPointsPy, py::arg("points"), py::arg("kind") = "airborne",
                  py::arg("name") = "array", py::arg("remove_outliers") = false, py::arg("voxel_size") = 0.0,
                  py::arg("keep_duplicates") = false,
                  "Map from an (N, 3) array-like of x, y, z [m] (float64 C-contiguous arrays are read in place).\n"
                  "kind: 'airborne' (2.5D: below a sampled point is solid) or 'full3d'. Non-finite points and\n"
                  "exact duplicates are dropped (keep_duplicates=True keeps them); remove_outliers and\n"
                  "voxel_size [m] clean as torrt_plan's --remove-outliers / --voxel-size. Raises MapError if no\n"
                  "usable point remains. The GIL is released while the kd-tree is built.")
      .def_property_readonly("kind", [](const PyMap& s) { return toString(s.kind); },
                             "'airborne' or 'full3d': the obstacle model plans use")
      .def_property_readonly("source", [](const PyMap& s) { return s.map->source(); }, "file path or name")
      .def_property_readonly("format", [](const PyMap& s) { return s.format; },
                             "file format ('ply-binary_little_endian', 'las-1.2-pdrf3', ...), 'array' or 'generated'")
      .def_property_readonly("crs", [](const PyMap& s) { return s.info.crs; }, "the file's CRS ('' if none stated)")
      .def("__len__", [](const PyMap& s) { return s.map->size(); })
      .def_property_readonly("size", [](const PyMap& s) { return s.map->size(); }, "number of points after cleaning")
      .def_property_readonly(
          "points",
          [](const PyMap& s) {
            const auto& pts = s.map->points();
            const Vec3 off = s.map->offset();
            py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(3)});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < pts.size(); ++i)
              for (int c = 0; c < 3; ++c) w(static_cast<py::ssize_t>(i), c) = static_cast<double>(pts[i][c]) + off[c];
            return out;
          },
          "(N, 3) float64 copy of the cleaned points, file frame [m] (stored as float32 in the local frame)")
      .def_property_readonly("bounds", [](const PyMap& s) { return boxArray(s.map->bounds(), s.map->offset()); },
                             "(2, 3): minimum and maximum corner of the points, file frame [m]")
      .def_property_readonly("offset", [](const PyMap& s) { return vecArray(s.map->offset()); },
                             "file frame minus the internal local frame [m] (non-zero for UTM-sized coordinates)")
      .def_property_readonly("cleaning", [](const PyMap& s) { return cleaningDict(s.map->cleaning()); },
                             "what cleaning did, in point counts")
      .def(
          "nearest_distance",
          [](const PyMap& s, const py::object& p) {
            const Vec3 q = s.map->toLocal(toVec3(p, "p"));
            py::gil_scoped_release release;
            return s.map->nearestDistance(q);
          },
          py::arg("p"), "Distance [m] from p (file frame) to the nearest map point (exact, kd-tree).")
      .def(
          "analyze",
          [](const PyMap& s, const py::object& seed, std::optional<double> step_size, std::optional<double> safe_distance,
             double safe_ratio, std::optional<double> ceiling, double min_density) {
            AnalysisParams p;
            p.seed = u64Arg(seed, "seed");
            p.step_size = step_size;
            p.safe_distance = safe_distance;
            p.safe_ratio = safe_ratio;
            p.ceiling = ceiling;
            p.min_density = min_density;
            return runAnalysis(s, p);
          },
          py::arg("seed") = 1, py::arg("step_size") = py::none(), py::arg("safe_distance") = py::none(),
          py::arg("safe_ratio") = 0.6, py::arg("ceiling") = py::none(), py::arg("min_density") = 0.25,
          "The map analysis (Algorithm 3) torrt_plan --analyze-only prints: density, spacing, StepSize,\n"
          "safe distance S and C-space. The keywords are torrt_plan's: seed (subsample), step_size [m],\n"
          "safe_distance [m], safe_ratio (S = ratio x StepSize, in [0.5, 0.8]), ceiling (absolute\n"
          "altitude [m]) and min_density [pts/m^2]. Never raises for a sparse map: see Analysis.ok.")
      .def("__repr__", [](const PyMap& s) {
        return "<torrt.Map " + s.map->source() + ": " + std::to_string(s.map->size()) + " points, " +
               toString(s.kind) + ">";
      });

  m.def("load_map", &loadMapPy, py::arg("path"), py::arg("kind") = "airborne", py::arg("remove_outliers") = false,
        py::arg("voxel_size") = 0.0, py::arg("keep_duplicates") = false,
        "Reads and cleans a map file, as torrt_plan --map does: .ply, .pcd, .xyz/.txt/.csv, .las, .3dmap.\n"
        "kind: 'airborne' (default) or 'full3d'. Raises IoError (missing, unreadable or malformed file)\n"
        "or MapError (no usable points), with torrt_plan's message. The GIL is released while loading.");
  m.def("campus", &campusPy, py::arg("kind") = "airborne",
        "The embedded campus map torrt_plan uses without --map (270 x 270 x 53 m, 352,663 points).");
  m.def(
      "campus_presets",
      []() {
        py::list out;
        for (const auto& q : campusPresets()) out.append(py::make_tuple(q.id, vecArray(q.start), vecArray(q.goal)));
        return out;
      },
      "The paper's test cases on the campus map (torrt_plan --preset N): a list of (id, start, goal) [m].");

  // ---- Analysis
  torrtClass<PyAnalysis>(m, "Analysis", "The map analysis (Algorithm 3). Lengths in metres, file frame.")
      .def_property_readonly("ok", [](const PyAnalysis& s) { return s.a.ok; }, "False: the map cannot be planned on")
      .def_property_readonly("failure", [](const PyAnalysis& s) { return s.a.failure; }, "why not, when not ok")
      .def_property_readonly("points", [](const PyAnalysis& s) { return s.a.points; })
      .def_property_readonly("samples", [](const PyAnalysis& s) { return s.a.samples; }, "subsample size")
      .def_property_readonly("density", [](const PyAnalysis& s) { return s.a.density_ptsm2; },
                             "mean surface density [pts/m^2]")
      .def_property_readonly("density_std", [](const PyAnalysis& s) { return s.a.density_std_ptsm2; }, "[pts/m^2]")
      .def_property_readonly("bbox_density", [](const PyAnalysis& s) { return s.a.bbox_density_ptsm2; },
                             "points / footprint area [pts/m^2]")
      .def_property_readonly("density_class", [](const PyAnalysis& s) { return toString(s.a.density_class); })
      .def_property_readonly(
          "spacing",
          [](const PyAnalysis& s) {
            py::dict d;
            d["min_m"] = s.a.spacing.min_m;
            d["median_m"] = s.a.spacing.median_m;
            d["mean_m"] = s.a.spacing.mean_m;
            d["p90_m"] = s.a.spacing.p90_m;
            d["p99_m"] = s.a.spacing.p99_m;
            d["max_m"] = s.a.spacing.max_m;
            return d;
          },
          "nearest-neighbour spacing statistics of the subsample [m]")
      .def_property_readonly("step_size_m", [](const PyAnalysis& s) { return s.a.step_size_m; }, "RRT StepSize [m]")
      .def_property_readonly("safe_distance_m", [](const PyAnalysis& s) { return s.a.safe_distance_m; },
                             "safe distance S [m]")
      .def_property_readonly("ground_z_m", [](const PyAnalysis& s) { return s.a.ground_z_m + s.offset.z(); })
      .def_property_readonly("top_z_m", [](const PyAnalysis& s) { return s.a.top_z_m + s.offset.z(); })
      .def_property_readonly("cspace", [](const PyAnalysis& s) { return boxArray(s.a.cspace, s.offset); },
                             "(2, 3): the C-space box, minimum and maximum corner [m]")
      .def_property_readonly("map_kind", [](const PyAnalysis& s) { return toString(s.a.map_kind); })
      .def_property_readonly("seed", [](const PyAnalysis& s) { return s.a.seed; })
      .def_property_readonly("analysis_time_s", [](const PyAnalysis& s) { return s.a.analysis_time_s; },
                             "wall time [s]")
      .def("__repr__", [](const PyAnalysis& s) {
        return "<torrt.Analysis " + std::string(s.a.ok ? "ok" : "FAIL") + ": density " +
               formatNumber(s.a.density_ptsm2) + " pts/m^2, StepSize " + formatNumber(s.a.step_size_m) + " m, S " +
               formatNumber(s.a.safe_distance_m) + " m>";
      });

  // ---- plan
  torrtClass<PyPlan>(m, "PlanResult", "What torrt.plan() found. Lengths in metres, file frame.")
      .def_property_readonly("solved", [](const PyPlan& s) { return s.result.solved(); })
      .def_property_readonly("status", [](const PyPlan& s) { return toString(s.result.status); },
                             "'solved', 'timeout', 'iteration_limit'")
      .def_property_readonly("message", [](const PyPlan& s) { return s.result.message; },
                             "why not solved ('' when solved)")
      .def_property_readonly("path", [](const PyPlan& s) { return pathArray(s.result.path, s.context->map.map->offset()); },
                             "(K, 3) float64: the certified RRT path, start first, goal last ((0, 3) unless solved)")
      .def_property_readonly("start", [](const PyPlan& s) { return vecArray(s.start_file); })
      .def_property_readonly("goal", [](const PyPlan& s) { return vecArray(s.goal_file); })
      .def_property_readonly("length_m", [](const PyPlan& s) { return s.result.length_m; })
      .def_property_readonly(
          "min_clearance_m", [](const PyPlan& s) -> py::object {
            if (!s.has_truth) return py::none();
            return py::float_(s.truth.clearance_m);
          },
          "exact distance of the path from the map under its rule [m] (None unless solved)")
      .def_property_readonly(
          "min_clearance_at", [](const PyPlan& s) -> py::object {
            if (!s.has_truth) return py::none();
            return vecArray(s.context->map.map->toFile(s.truth.at));
          },
          "the point of the path where it is closest to the map [m]")
      .def_property_readonly("seed", [](const PyPlan& s) { return s.result.seed; })
      .def_property_readonly("iterations", [](const PyPlan& s) { return s.result.iterations; })
      .def_property_readonly("tree_size", [](const PyPlan& s) { return s.result.tree_size; })
      .def_property_readonly("collision_queries", [](const PyPlan& s) { return s.result.collision_queries; })
      .def_property_readonly("planning_time_s", [](const PyPlan& s) { return s.result.planning_time_s; },
                             "wall time of the search [s]")
      .def_property_readonly("step_size_m", [](const PyPlan& s) { return s.context->analysis.a.step_size_m; })
      .def_property_readonly("safe_distance_m", [](const PyPlan& s) { return s.context->checker->safeDistance(); },
                             "S [m]: every point of the path is at least this far from the map")
      .def_property_readonly("analysis", [](const PyPlan& s) { return s.context->analysis; },
                             "the map analysis the plan ran with")
      .def("__repr__", [](const PyPlan& s) {
        return "<torrt.PlanResult " + toString(s.result.status) + ": " + std::to_string(s.result.path.size()) +
               " waypoints, " + formatNumber(s.result.length_m) + " m>";
      });

  m.def("plan", &planPy, py::arg("map"), py::arg("start"), py::arg("goal"), py::kw_only(), py::arg("goal_bias") = 0.1,
        py::arg("step_size") = py::none(), py::arg("safe_distance") = py::none(), py::arg("safe_ratio") = 0.6,
        py::arg("seed") = 1, py::arg("max_time") = 5.0, py::arg("max_iterations") = 1000000,
        py::arg("bidirectional") = false, py::arg("free_space_tries") = 10, py::arg("random_steps") = 0,
        py::arg("ceiling") = py::none(), py::arg("min_density") = 0.25,
        "Plans a certified collision-free path from start to goal (x, y, z in the map file's frame [m]),\n"
        "as torrt_plan does: map analysis, target-oriented RRT, every edge re-certified. Keywords are\n"
        "torrt_plan's flags with its defaults:\n"
        "  goal_bias        p_g, probability that the sample is the goal, in [0, 1]\n"
        "  step_size        RRT StepSize [m] (None: from the map analysis)\n"
        "  safe_distance    S [m] (None: safe_ratio x StepSize)\n"
        "  safe_ratio       S / StepSize in [0.5, 0.8] when safe_distance is None\n"
        "  seed             planner and analysis seed\n"
        "  max_time         planning budget [s]; max_iterations: iteration budget\n"
        "  bidirectional    also grow a tree from the goal\n"
        "  free_space_tries redraws of surely-blocked samples, [0, 1000]\n"
        "  random_steps     StepSizes toward a random sample per iteration (0 = auto)\n"
        "  ceiling          top of the C-space, absolute altitude [m] (None: over the tallest structure)\n"
        "  min_density      analysis failure threshold [pts/m^2]\n"
        "The map kind and cleaning come from the Map. No path within the budget is a status (solved is\n"
        "False), not an error. Raises InvalidArgument (bad option, start/goal not free, with why),\n"
        "MapUnusable (the analysis failed). The GIL is released while planning; several plans may run in\n"
        "threads on one Map. Ctrl-C (KeyboardInterrupt) stops a plan in the main thread.");

  // ---- smooth
  torrtClass<PyTrajectory>(m, "Trajectory",
                           "A certified, time-parameterised trajectory from torrt.smooth(). File frame, SI units.")
      .def_property_readonly("ok", [](const PyTrajectory& s) { return s.result.ok(); })
      .def_property_readonly("status", [](const PyTrajectory& s) { return toString(s.result.status); },
                             "'ok', 'repair_failed' (certified polyline fallback), 'limits_unreachable', "
                             "'input_unsafe' (the last two: empty)")
      .def_property_readonly("message", [](const PyTrajectory& s) { return s.result.message; })
      .def_property_readonly("empty", [](const PyTrajectory& s) { return s.result.trajectory.empty(); })
      .def_property_readonly("certified", [](const PyTrajectory& s) { return s.result.certified; },
                             "clearance >= S certified along the whole continuous curve")
      .def_property_readonly("fallback_used", [](const PyTrajectory& s) { return s.result.fallback_used; })
      .def_property_readonly("smoother", [](const PyTrajectory& s) { return toString(s.options.kind); })
      .def_property_readonly(
          "waypoints", [](const PyTrajectory& s) { return pathArray(s.result.waypoints, s.context->map.map->offset()); },
          "(K, 3) float64: the (shortcut) waypoint path, the rows of torrt_plan's path.csv")
      .def_property_readonly("duration_s", [](const PyTrajectory& s) { return s.result.duration_s; })
      .def_property_readonly("length_m", [](const PyTrajectory& s) { return s.result.trajectory_length_m; },
                             "arc length of the trajectory [m]")
      .def_property_readonly("waypoints_length_m", [](const PyTrajectory& s) { return pathLength(s.result.waypoints); })
      .def_property_readonly("max_speed_mps", [](const PyTrajectory& s) { return s.result.max_speed_mps; })
      .def_property_readonly("max_accel_mps2", [](const PyTrajectory& s) { return s.result.max_accel_mps2; })
      .def_property_readonly(
          "min_clearance_m",
          [](const PyTrajectory& s) -> py::object {
            if (s.result.trajectory.empty()) return py::none();
            return py::float_(s.truth.clearance_m);
          },
          "distance of the trajectory from the map [m]: exact for its 100 Hz chords less max|a| dt^2/8")
      .def_property_readonly(
          "min_clearance_t_s",
          [](const PyTrajectory& s) -> py::object {
            if (s.result.trajectory.empty()) return py::none();
            return py::float_(s.truth.t_s);
          },
          "when the trajectory is closest to the map [s]")
      .def_property_readonly(
          "waypoints_min_clearance_m",
          [](const PyTrajectory& s) -> py::object {
            if (s.result.trajectory.empty()) return py::none();
            return py::float_(s.waypoint_truth.clearance_m);
          },
          "exact distance of the waypoint polyline from the map [m]")
      .def_property_readonly("safe_distance_m", [](const PyTrajectory& s) { return s.context->checker->safeDistance(); })
      .def_property_readonly("sample_rate_hz", [](const PyTrajectory& s) { return s.options.sample_rate_hz; })
      .def_property_readonly("seed", [](const PyTrajectory& s) { return s.result.seed; })
      .def_property_readonly("columns", [](const PyTrajectory&) { return trajectoryCsvColumns(); },
                             "the column names of sample(), those of trajectory.csv")
      .def("sample", &sampleArray, py::arg("rate_hz") = py::none(),
           "(T, 12) float64 array in the trajectory.csv columns (t_s, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps,\n"
           "ax_mps2, ay_mps2, az_mps2, yaw_rad, yaw_rate_radps): rows at t = k / rate_hz and one exactly at\n"
           "the end. rate_hz defaults to the sample_rate given to smooth() (100 Hz); formatted with '%.6f'\n"
           "the rows are torrt_plan's trajectory.csv.")
      .def(
          "trajectory_csv",
          [](const PyTrajectory& s, std::optional<double> rate_hz) {
            const double rate = rate_hz ? *rate_hz : s.options.sample_rate_hz;
            if (!(rate > 0.0) || !std::isfinite(rate) || rate > 10000.0)
              throw InvalidArgument("rate_hz: must be in (0, 10000], got " + formatNumber(rate));
            py::gil_scoped_release release;
            return trajectoryCsv(s.result.trajectory, rate, s.context->map.map->offset());
          },
          py::arg("rate_hz") = py::none(),
          "The text of torrt_plan's trajectory.csv for this trajectory (the library's writer): sample()'s rows,\n"
          "'%.6f', with the header. Write it with open(..., 'w').write(...).")
      .def(
          "path_csv",
          [](const PyTrajectory& s) {
            std::string out = "x_m,y_m,z_m\n";
            char buf[128];
            const Vec3 off = s.context->map.map->offset();
            for (const Vec3& p : s.result.waypoints) {
              const Vec3 q = p + off;
              std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f\n", q.x(), q.y(), q.z());
              out += buf;
            }
            return out;
          },
          "The text of torrt_plan's path.csv: the waypoints, '%.4f', with the header.")
      .def("__repr__", [](const PyTrajectory& s) {
        return "<torrt.Trajectory " + toString(s.options.kind) + " " + toString(s.result.status) + ": " +
               formatNumber(s.result.duration_s) + " s, " + std::to_string(s.result.waypoints.size()) + " waypoints>";
      });

  m.def("smooth", &smoothPy, py::arg("map"), py::arg("path"), py::kw_only(), py::arg("smoother") = "minsnap",
        py::arg("max_speed") = 5.0, py::arg("max_accel") = 3.0, py::arg("max_vertical_speed") = py::none(),
        py::arg("max_vertical_accel") = py::none(), py::arg("sample_rate") = 100.0, py::arg("yaw") = "velocity",
        py::arg("fixed_yaw") = 0.0, py::arg("seed") = py::none(), py::arg("step_size") = py::none(),
        py::arg("safe_distance") = py::none(), py::arg("safe_ratio") = 0.6, py::arg("ceiling") = py::none(),
        py::arg("min_density") = 0.25,
        "Smooths a path into a certified trajectory, as torrt_plan does after planning.\n"
        "path: a PlanResult (its analysis, S and C-space are reused; seed defaults to the plan's) or an\n"
        "(N, 3) array [m], which is checked under the analysis the keywords step_size, safe_distance,\n"
        "safe_ratio, ceiling, min_density and seed (default 1) give, as for plan().\n"
        "  smoother            'none', 'shortcut', 'bspline' or 'minsnap'\n"
        "  max_speed [m/s], max_accel [m/s^2], max_vertical_speed [m/s], max_vertical_accel [m/s^2]\n"
        "  sample_rate         default rate of Trajectory.sample() [Hz]\n"
        "  yaw                 'velocity' (face the direction of travel) or 'fixed' (fixed_yaw [rad])\n"
        "A trajectory that cannot meet the limits is a status (ok False, empty), not an error. Raises\n"
        "InvalidArgument for bad options. The GIL is released while smoothing.");

  // ---- fly
  torrtClass<PyFlight>(m, "Flight", "A simulated flight from torrt.fly(). File frame, SI units.")
      .def_property_readonly("ok", [](const PyFlight& s) { return s.status == "completed"; },
                             "completed, and (with map / battery_wh) none of the failures below")
      .def_property_readonly("status", [](const PyFlight& s) { return s.status; },
                             "torrt_fly's status: 'completed', 'diverged', 'integrator_failed'; with map "
                             "'outside_known_map', 'collided', 'margin_violated'; with battery_wh 'battery_exhausted'")
      .def_property_readonly("message", [](const PyFlight& s) { return s.message; })
      .def_property_readonly("simulation_status", [](const PyFlight& s) { return toString(s.result.status); },
                             "the simulator's own status: 'completed', 'diverged' or 'integrator_failed'")
      .def_property_readonly(
          "clearance",
          [](const PyFlight& s) -> py::object {
            if (!s.clearance) return py::none();
            const FlightClearance& c = *s.clearance;
            py::dict d;
            d["safe_distance_m"] = c.safe_distance_m;
            d["body_radius_m"] = c.body_radius_m;
            d["min_clearance_m"] = c.min_clearance_m;
            d["min_clearance_t_s"] = c.min_clearance_t_s;
            d["min_clearance_at_m"] = vecArray(c.min_clearance_at);
            d["planned_min_clearance_m"] = c.planned_min_clearance_m;
            d["margin_violated"] = c.min_clearance_m < c.safe_distance_m;
            d["collided"] = c.min_clearance_m < c.body_radius_m;
            d["samples_outside_map"] = c.samples_outside_map;
            d["samples_above_ceiling"] = c.samples_above_ceiling;
            return d;
          },
          "with map: torrt_fly's clearance report, the exact distance of the flown polyline from the map [m], "
          "when [s] and where [m] it is closest (None without map)")
      .def_property_readonly("times", [](const PyFlight& s) {
        const auto& log = s.result.log;
        py::array_t<double> out(static_cast<py::ssize_t>(log.size()));
        auto w = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < log.size(); ++i) w(static_cast<py::ssize_t>(i)) = log[i].t_s;
        return out;
      }, "(T,) log times [s]")
      .def_property_readonly("positions", [](const PyFlight& s) {
        return logArray(s, 3, [&](const FlightSample& f, double* row) {
          for (int c = 0; c < 3; ++c) row[c] = f.state.p_w_m[c] + s.offset[c];
        });
      }, "(T, 3) flown positions [m]")
      .def_property_readonly("desired_positions", [](const PyFlight& s) {
        return logArray(s, 3, [&](const FlightSample& f, double* row) {
          for (int c = 0; c < 3; ++c) row[c] = f.desired.p_w_m[c] + s.offset[c];
        });
      }, "(T, 3) the trajectory's positions at the log times [m]")
      .def_property_readonly("velocities", [](const PyFlight& s) {
        return logArray(s, 3, [&](const FlightSample& f, double* row) {
          for (int c = 0; c < 3; ++c) row[c] = f.state.v_w_mps[c];
        });
      }, "(T, 3) flown velocities [m/s]")
      .def_property_readonly("rotor_thrusts", [](const PyFlight& s) {
        return logArray(s, 4, [&](const FlightSample& f, double* row) {
          for (int c = 0; c < 4; ++c) row[c] = f.rotor_thrust_N[c];
        });
      }, "(T, 4) rotor thrusts [N]")
      .def_property_readonly("rms_error_m", [](const PyFlight& s) { return s.result.metrics.rms_position_error_m; },
                             "RMS of |p - p_des| over every controller tick [m]")
      .def_property_readonly("max_error_m", [](const PyFlight& s) { return s.result.metrics.max_position_error_m; })
      .def_property_readonly("final_error_m", [](const PyFlight& s) { return s.result.metrics.final_position_error_m; })
      .def_property_readonly("max_tilt_rad", [](const PyFlight& s) { return s.result.metrics.max_tilt_rad; })
      .def_property_readonly("max_thrust_N", [](const PyFlight& s) { return s.result.metrics.max_thrust_N; })
      .def_property_readonly("max_speed_mps", [](const PyFlight& s) { return s.result.metrics.max_speed_mps; })
      .def_property_readonly("time_reached_s", [](const PyFlight& s) { return s.result.time_reached_s; })
      .def_property_readonly("flight_time_s", [](const PyFlight& s) { return s.result.time_reached_s - s.start_time_s; })
      .def_property_readonly("energy_wh", [](const PyFlight& s) { return s.energy.energy_Wh; },
                             "rotor energy (momentum theory, torrt_fly's model) [Wh]")
      .def_property_readonly("integrator_steps", [](const PyFlight& s) { return s.result.integrator_steps; })
      .def("__repr__", [](const PyFlight& s) {
        return "<torrt.Flight " + toString(s.result.status) + ": rms error " +
               formatNumber(s.result.metrics.rms_position_error_m) + " m>";
      });

  m.def("fly", &flyPy, py::arg("trajectory"), py::kw_only(), py::arg("wind") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 1.0, py::arg("seed") = 1,
        py::arg("rate") = 500.0, py::arg("log_rate") = 100.0, py::arg("settle_time") = 2.0,
        py::arg("integrator") = "adams", py::arg("rtol") = 1e-6, py::arg("atol") = 1e-6,
        py::arg("restart_each_tick") = false, py::arg("motor_time_constant") = 0.0, py::arg("mass_ratio") = 1.0,
        py::arg("inertia_ratio") = 1.0, py::arg("position_noise") = 0.0, py::arg("velocity_noise") = 0.0,
        py::arg("attitude_noise") = 0.0, py::arg("rate_noise") = 0.0, py::arg("paper_controller") = false,
        py::arg("map") = nullptr, py::arg("safe_distance") = py::none(), py::arg("body_radius") = py::none(),
        py::arg("battery_wh") = py::none(),
        "Flies a trajectory with torrt_fly's simulated quadrotor (13-state model, CVODE, cascaded\n"
        "controller). trajectory: a Trajectory (flown exactly) or a (T, 10..12) array in the\n"
        "trajectory.csv columns (interpolated as torrt_fly does). Keywords are torrt_fly's flags:\n"
        "wind (vx, vy, vz) [m/s], gust_intensity [m/s], gust_time_constant [s], seed, rate (controller)\n"
        "[Hz], log_rate [Hz], settle_time [s], integrator 'adams'|'bdf', rtol, atol, motor_time_constant\n"
        "[s], mass_ratio, inertia_ratio, position_noise [m], velocity_noise [m/s], attitude_noise [rad],\n"
        "rate_noise [rad/s], paper_controller, and for the clearance report map (a Map; its kind is the rule),\n"
        "safe_distance [m] (None: from the map analysis, seeded by seed), body_radius [m] (None: arm +\n"
        "rotor radius, 0.352 m) and battery_wh [Wh]. Failures are statuses, as torrt_fly's exit codes:\n"
        "diverged, outside_known_map, collided, margin_violated, battery_exhausted. The GIL is released\n"
        "while flying.");

  // ---- flight check
  torrtClass<PyFlightCheck>(m, "FlightCheck", "What torrt.flight_check() found. File frame, SI units.")
      .def_property_readonly("passed", [](const PyFlightCheck& s) { return s.result.passed(); })
      .def_property_readonly("status", [](const PyFlightCheck& s) { return toString(s.result.status); },
                             "'passed', 'margin_limit', 'replan_failed' or 'flight_failed'")
      .def_property_readonly("message", [](const PyFlightCheck& s) { return s.result.message; })
      .def_property_readonly("margin_m", [](const PyFlightCheck& s) { return s.result.margin_m; },
                             "the clearance margin beyond S the returned trajectory was certified with [m]")
      .def_property_readonly("worst_clearance_m", [](const PyFlightCheck& s) { return s.result.worst_clearance_m; },
                             "the smallest exact clearance of the returned trajectory's flights [m]")
      .def_property_readonly("plan", [](const PyFlightCheck& s) { return s.plan; },
                             "the returned path (the given plan unless re-planned)")
      .def_property_readonly("trajectory", [](const PyFlightCheck& s) { return s.trajectory; },
                             "the returned trajectory (torrt_plan --wind-envelope's path.csv and trajectory.csv)")
      .def_property_readonly(
          "rounds",
          [](const PyFlightCheck& s) {
            const Vec3 off = s.trajectory.context->map.map->offset();
            py::list rounds;
            for (const FlightCheckRound& r : s.result.rounds) {
              py::list flights;
              for (const CheckFlight& f : r.flights) {
                py::dict d;
                d["wind_mps"] = vecArray(f.wind_w_mps);
                d["gust_seed"] = f.seed;
                d["status"] = toString(f.status);
                d["min_clearance_m"] = f.min_clearance_m;
                d["min_clearance_t_s"] = f.min_clearance_t_s;
                d["min_clearance_at_m"] = vecArray(f.min_clearance_at + off);
                d["rms_error_m"] = f.rms_error_m;
                d["max_error_m"] = f.max_error_m;
                d["samples_outside_map"] = f.samples_outside_map;
                flights.append(d);
              }
              py::dict d;
              d["margin_m"] = r.margin_m;
              d["worst_clearance_m"] = r.worst_clearance_m;
              d["worst_error_m"] = r.worst_error_m;
              d["flights"] = flights;
              rounds.append(d);
            }
            return rounds;
          },
          "every round: its margin [m], worst clearance [m], worst tracking error [m] and flights")
      .def("__repr__", [](const PyFlightCheck& s) {
        return "<torrt.FlightCheck " + toString(s.result.status) + ": margin " + formatNumber(s.result.margin_m) +
               " m, worst clearance " + formatNumber(s.result.worst_clearance_m) + " m>";
      });

  m.def("flight_check", &flightCheckPy, py::arg("trajectory"), py::kw_only(), py::arg("wind_envelope"),
        py::arg("gust_intensity") = py::none(), py::arg("envelope_directions") = 8, py::arg("envelope_seeds") = 1,
        py::arg("seed") = py::none(),
        "torrt_plan --wind-envelope: flies a trajectory smoothed from a PlanResult in simulation with\n"
        "wind_envelope [m/s] of mean wind from envelope_directions horizontal directions, with gusts\n"
        "(gust_intensity [m/s] per axis, default 0.3 x wind_envelope; envelope_seeds gust seeds per\n"
        "direction, from seed, default the plan's), measures each flight's exact clearance, and where\n"
        "one misses S re-plans and re-smooths with a margin (docs/flight.md). A check that does not pass\n"
        "is a status (torrt_plan's exit code 11), not an error. The GIL is released while it runs.");

  m.attr("__version__") = "0.1.0";
}
