#pragma once
// Internal to the Python bindings: the Python-side objects, the conversions and the pipeline the
// binding files (bind_map_plan.cpp, bind_flight.cpp) and the module (torrt_module.cpp) share.
#include "torrt/torrt.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace torrt_py {

namespace py = pybind11;
using namespace torrt;

// ---- exceptions: the Python classes created at import (torrt_module.cpp); the translator maps
// the C++ hierarchy onto them
extern PyObject* g_error;
extern PyObject* g_invalid_argument;
extern PyObject* g_io_error;
extern PyObject* g_map_error;
extern PyObject* g_map_unusable;
extern PyObject* g_internal_error;

/// Raised by the bindings themselves (map unusable, internal checks).
struct MapUnusable : MapError {
  using MapError::MapError;
};

struct InternalError : Error {
  using Error::Error;
};

// ---- conversions
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
/// obj as a C-contiguous float64 array (no copy when it is one already); empty (false) when it
/// converts to none, so that the caller names the argument in its error.
DoubleArray asDoubleArray(const py::object& obj);

// ---- the Python-side objects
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

struct PyAnalysis {
  MapAnalysis a;
  AnalysisOptions options;
  Vec3 offset{Vec3::Zero()};
};

/// The analysis and checker a plan ran with, for smooth() to reuse.
struct PlanContext {
  PyMap map;
  PyAnalysis analysis;
  CheckerPtr checker;
};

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
  std::string status;  ///< torrt_fly's: the simulation's, or the first failure found
  std::string message;
  std::optional<FlightClearance> clearance;
  std::optional<double> battery_wh;
};

struct PyFlightCheck {
  FlightCheckResult result;
  FlightCheckOptions options;
  PyPlan plan;
  PyTrajectory trajectory;
};

// ---- functions (pipeline.cpp; fly and flight check in flight.cpp)
PyObject* makeException(py::module_& m, const char* name, const py::tuple& bases, const char* doc);
Vec3 toVec3(const py::object& obj, const char* name);
py::array_t<double> pathArray(const Path& path, const Vec3& offset);
py::array_t<double> vecArray(const Vec3& v);
py::array_t<double> boxArray(const Aabb& box, const Vec3& offset);
std::uint64_t u64Arg(const py::object& v, const char* name);
/// The analysis keywords plan(), smooth() and Map.analyze() take, as analysis options.
AnalysisOptions analysisKeywords(std::uint64_t seed, std::optional<double> step_size,
                                 std::optional<double> safe_distance, double safe_ratio, std::optional<double> ceiling,
                                 double min_density);
/// The analysis of m with the options given (their map kind is the map's).
PyAnalysis runAnalysis(const PyMap& m, const AnalysisOptions& given);
/// The checker of a map and its analysis, as torrt_plan makes it; MapUnusable if the analysis failed.
CheckerPtr makeChecker(const PyMap& m, const PyAnalysis& an);
/// A plan's edges re-certified and its exact clearance, as torrt_plan makes them.
void finishPlan(PyPlan& out);
/// A smoothing result's checks and exact clearances, as torrt_plan makes them.
void finishTrajectory(PyTrajectory& out);
py::array_t<double> sampleArray(const PyTrajectory& t, std::optional<double> rate_hz);
PyMap loadMapPy(const std::string& path, const std::string& kind, bool remove_outliers, double voxel_size,
                bool keep_duplicates);
PyMap fromPointsPy(const py::object& points, const std::string& kind, const std::string& name, bool remove_outliers,
                   double voxel_size, bool keep_duplicates);
PyMap campusPy(const std::string& kind);
PyPlan planPy(const PyMap& m, const py::object& start_obj, const py::object& goal_obj, double goal_bias,
              std::optional<double> step_size, std::optional<double> safe_distance, double safe_ratio,
              const py::object& seed_obj, double max_time, const py::object& max_iterations_obj, bool bidirectional,
              int free_space_tries, int random_steps, std::optional<double> ceiling, double min_density);
PyTrajectory smoothPy(const PyMap& m, const py::object& path_or_plan, const std::string& smoother, double max_speed,
                      double max_accel, std::optional<double> max_vertical_speed,
                      std::optional<double> max_vertical_accel, double sample_rate, const std::string& yaw,
                      double fixed_yaw, const py::object& seed_obj, std::optional<double> step_size,
                      std::optional<double> safe_distance, double safe_ratio, std::optional<double> ceiling,
                      double min_density);
PyFlight flyPy(const py::object& traj, const py::object& wind, double gust_intensity, double gust_time_constant,
               const py::object& seed_obj, double rate, double log_rate, double settle_time,
               const std::string& integrator, double rtol, double atol, bool restart_each_tick,
               double motor_time_constant, double mass_ratio, double inertia_ratio, double position_noise,
               double velocity_noise, double attitude_noise, double rate_noise, bool paper_controller, const PyMap* map,
               std::optional<double> safe_distance, std::optional<double> body_radius,
               std::optional<double> battery_wh);
PyFlightCheck flightCheckPy(const PyTrajectory& traj, double wind_envelope, std::optional<double> gust_intensity,
                            const py::object& directions_obj, const py::object& seeds_obj, const py::object& seed_obj);
py::dict cleaningDict(const CleaningReport& c);

template <typename F>
py::array_t<double> logArray(const PyFlight& f, int cols, F&& fill) {
  const auto& log = f.result.log;
  py::array_t<double> out({static_cast<py::ssize_t>(log.size()), static_cast<py::ssize_t>(cols)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < log.size(); ++i) fill(log[i], &w(static_cast<py::ssize_t>(i), 0));
  return out;
}

/// A class of the package: named torrt.X (not torrt._torrt.X) in help(), reprs and signatures.
template <typename T>
py::class_<T> torrtClass(py::module_& m, const char* name, const char* doc) {
  py::class_<T> c(m, name, doc);
  c.attr("__module__") = "torrt";
  return c;
}

// ---- the bindings, by part of the pipeline
void bindMapAndPlan(py::module_& m);
void bindFlight(py::module_& m);

}  // namespace torrt_py
