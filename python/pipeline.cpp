// The Python bindings' pipeline (load / analyse / plan / smooth / fly), over the public C++ API,
// as torrt_plan and torrt_fly run it; the bindings (bind_*.cpp) expose it.
#include "bindings.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace torrt_py {

// ---- exceptions ---------------------------------------------------------------------------
// Python classes created at import; the translator maps the C++ hierarchy onto them.
PyObject* g_error = nullptr;
PyObject* g_invalid_argument = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_map_error = nullptr;
PyObject* g_map_unusable = nullptr;
PyObject* g_internal_error = nullptr;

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
DoubleArray asDoubleArray(const py::object& obj) {
  try {
    return DoubleArray::ensure(obj);
  } catch (const py::error_already_set&) {
    return DoubleArray();
  }
}

Vec3 toVec3(const py::object& obj, const char* name) {
  const DoubleArray a = asDoubleArray(obj);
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

namespace {
/// (N, 3) file-frame points -> the map's local frame.
Path pathFromArray(const py::object& obj, const char* name, const Vec3& offset) {
  const DoubleArray a = asDoubleArray(obj);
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
}  // namespace

namespace {
/// An integer keyword (seeds, budgets) as torrt_plan's u64 flags take it, in [min, 2^64): a value
/// out of that range, fractional or not an integer is an InvalidArgument naming the keyword and
/// the range, not a TypeError.
std::uint64_t u64ArgFrom(const py::object& v, const char* name, std::uint64_t min) {
  const std::string range = "[" + std::to_string(min) + ", 2^64)";
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
    throw InvalidArgument(std::string(name) + ": expected an integer in " + range + ", got " +
                          py::repr(v).cast<std::string>());
  const unsigned long long x = PyLong_AsUnsignedLongLong(v.ptr());
  const bool overflow = x == static_cast<unsigned long long>(-1) && PyErr_Occurred();
  if (overflow) PyErr_Clear();
  if (overflow || x < min)
    throw InvalidArgument(std::string(name) + ": '" + py::str(v).cast<std::string>() + "' must be in " + range);
  return static_cast<std::uint64_t>(x);
}

/// A number as text, "inf" / "nan" included (formatNumber writes JSON's null for those).
std::string numberText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return formatNumber(v);
}

}  // namespace

std::uint64_t u64Arg(const py::object& v, const char* name) { return u64ArgFrom(v, name, 0); }

/// sample()'s and trajectory_csv()'s rate_hz, checked (bind_map_plan.cpp declares it).
double sampleRate(const PyTrajectory& t, std::optional<double> rate_hz) {
  const double rate = rate_hz ? *rate_hz : t.options.sample_rate_hz;
  if (!(rate > 0.0) || !std::isfinite(rate) || rate > 10000.0)
    throw InvalidArgument("rate_hz: must be in (0, 10000], got " + numberText(rate));
  const Trajectory& traj = t.result.trajectory;
  // Rows at t = k / rate_hz and one at the end: below one row per duration the start row may be
  // lost (Trajectory::sample merges a row within 1/1000 of a period of the end into it), so a
  // rate that leaves fewer than the start and the end rows is refused (cheap to try: <= 2 rows).
  if (!traj.empty() && rate * traj.duration() < 1.0 && traj.sample(1.0 / rate).size() < 2)
    throw InvalidArgument(
        "rate_hz: " + numberText(rate) + " Hz gives fewer than 2 rows over the trajectory's duration of " +
        numberText(traj.duration()) +
        " s (only the end); give rate_hz >= 1 / duration = " + numberText(1.0 / traj.duration()) + " Hz");
  return rate;
}

namespace {
/// An array-like of real numbers: numpy would cast bool, complex (dropping the imaginary part),
/// object, string and date arrays to float64 without a word, so only integer and floating dtypes
/// pass; anything else is an InvalidArgument naming the argument and the dtype.
void requireRealArray(const py::object& obj, const char* name) {
  py::array a;
  try {
    a = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
    return;  // no array: the caller's shape error names the argument
  }
  if (!a) {
    PyErr_Clear();
    return;
  }
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw InvalidArgument(std::string(name) + ": dtype " + py::str(a.dtype()).cast<std::string>() +
                          " is not a real number type (give an integer or floating array)");
}
}  // namespace

// ---- the Python-side objects --------------------------------------------------------------

namespace {
AnalysisOptions analysisOptions(const PyMap& m, const AnalysisOptions& given) {
  AnalysisOptions a = given;
  a.map_kind = m.kind;
  a.validate();
  // Parameters that only make sense relative to the map, checked as torrt_plan checks them.
  if (const MapRelativeProblem p = mapRelativeProblem(*m.map, a); p.field != MapRelativeProblem::Field::None) {
    using Field = MapRelativeProblem::Field;
    const char* name = p.field == Field::StepSize       ? "step_size"
                       : p.field == Field::SafeDistance ? "safe_distance"
                                                        : "ceiling";
    const double v = p.field == Field::StepSize       ? *a.step_size_m
                     : p.field == Field::SafeDistance ? *a.safe_distance_m
                                                      : *a.ceiling_m;
    throw InvalidArgument(std::string(name) + ": " + formatNumber(v) + " " + p.what);
  }
  return a;
}
}  // namespace

AnalysisOptions analysisKeywords(std::uint64_t seed, std::optional<double> step_size,
                                 std::optional<double> safe_distance, double safe_ratio, std::optional<double> ceiling,
                                 double min_density) {
  AnalysisOptions a;
  a.seed = seed;
  a.step_size_m = step_size;
  a.safe_distance_m = safe_distance;
  a.safe_ratio = safe_ratio;
  a.ceiling_m = ceiling;
  a.min_density_ptsm2 = min_density;
  return a;
}

PyAnalysis runAnalysis(const PyMap& m, const AnalysisOptions& given) {
  PyAnalysis out;
  out.options = analysisOptions(m, given);
  out.offset = m.map->offset();
  py::gil_scoped_release release;
  out.a = analyzeMap(*m.map, out.options);
  return out;
}

CheckerPtr makeChecker(const PyMap& m, const PyAnalysis& an) {
  if (!an.a.ok) throw MapUnusable("map " + m.map->source() + " is unusable: " + an.a.failure);
  py::gil_scoped_release release;
  CheckerOptions options = checkerOptions(an.a);
  options.safe_distance_m += m.views.inflation_m;
  // The scan's holes are unknown space, kept out as torrt_plan keeps them by default
  // (collision/coverage.hpp); a .3dmap's declared grid is known space.
  if (!m.info.declared_bounds) options.zones = holeZones(findCoverageHoles(m.views.as_read->points()));
  return makeKdTreeChecker(m.views.certified, options);
}

namespace {
/// A map's analysis and checker, as plan() and smooth() run with them.
std::shared_ptr<PlanContext> planContext(const PyMap& m, const AnalysisOptions& p) {
  auto ctx = std::make_shared<PlanContext>();
  ctx->map = m;
  ctx->analysis = runAnalysis(m, p);
  ctx->checker = makeChecker(m, ctx->analysis);
  return ctx;
}
}  // namespace

py::array_t<double> sampleArray(const PyTrajectory& t, std::optional<double> rate_hz) {
  const double rate = sampleRate(t, rate_hz);
  std::vector<FlatState> samples;
  {
    py::gil_scoped_release release;
    if (!t.result.trajectory.empty()) samples = t.result.trajectory.sample(1.0 / rate);
  }
  const Vec3 off = t.context->map.map->offset();
  py::array_t<double> out(
      {static_cast<py::ssize_t>(samples.size()), static_cast<py::ssize_t>(kTrajectoryCsvColumnCount)});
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
namespace {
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
}  // namespace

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
  requireRealArray(points, "points");
  const DoubleArray a = asDoubleArray(points);  // no copy for a C-contiguous float64 array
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
  const std::uint64_t max_iterations = u64ArgFrom(max_iterations_obj, "max_iterations", 1);
  if (!std::isfinite(max_time))  // RrtOptions would say "inf must be > 0"
    throw InvalidArgument("max_time: '" + numberText(max_time) + "' must be a finite number > 0 [s]");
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

  const std::shared_ptr<PlanContext> ctx =
      planContext(m, analysisKeywords(seed, step_size, safe_distance, safe_ratio, ceiling, min_density));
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

namespace {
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
}  // namespace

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
    if (!plan.result.solved())
      throw InvalidArgument("path: the plan is not solved (" + toString(plan.result.status) + ")");
    if (step_size || safe_distance || ceiling)
      throw InvalidArgument(
          "step_size, safe_distance, ceiling: given with a plan, whose analysis smooth() reuses; "
          "pass plan.path to smooth under other parameters");
    PyTrajectory t = smoothImpl(plan.context, plan.result.path, smoother, max_speed, max_accel, max_vertical_speed,
                                max_vertical_accel, sample_rate, yaw, fixed_yaw, seed.value_or(plan.result.seed));
    t.plan = plan;
    return t;
  }
  const Path path = pathFromArray(path_or_plan, "path", m.map->offset());
  const AnalysisOptions ap =
      analysisKeywords(seed.value_or(1), step_size, safe_distance, safe_ratio, ceiling, min_density);
  return smoothImpl(planContext(m, ap), path, smoother, max_speed, max_accel, max_vertical_speed, max_vertical_accel,
                    sample_rate, yaw, fixed_yaw, ap.seed);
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

}  // namespace torrt_py
