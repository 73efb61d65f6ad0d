#pragma once
// The smoothing stage of the pipeline: RRT path in, certified time-parameterised trajectory out.
// The one entry point the CLI calls is smoothPath(); see docs/smoothing.md.
//
//   kind      waypoints (path.csv)          trajectory (trajectory.csv)
//   none      the RRT path as given         rest-to-rest trapezoid per segment
//   shortcut  densified + shortcut path     rest-to-rest trapezoid per segment
//   bspline   densified + shortcut path     cubic B-spline, knots spaced in time, repaired, certified
//   minsnap   shortcut path, corners cut    degree-7 min-snap, Ceres times, repaired, certified
//
// Never unsafe: a trajectory is returned only if clearance >= S is certified along the whole
// continuous curve (polyline: by checkSegment; curves: certifyTrajectory). If the repair loop
// gives up, status is RepairFailed and the trajectory is the certified polyline fallback.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"
#include "torrt/smoothing/certify.hpp"
#include "torrt/smoothing/limits.hpp"
#include "torrt/smoothing/shortcut.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace torrt {

enum class SmootherKind { None, Shortcut, BSpline, MinSnap };
std::string toString(SmootherKind kind);
/// Parses "none|shortcut|bspline|minsnap"; throws InvalidArgument naming `field` otherwise.
SmootherKind parseSmootherKind(const std::string& text, const std::string& field = "smoother");

enum class SmoothingStatus {
  Ok,
  RepairFailed,       ///< the curve could not be certified within max_repairs: polyline fallback returned
  LimitsUnreachable,  ///< meeting the limits needs a duration above max_duration_s: no trajectory
  InputUnsafe,        ///< a segment of the input path is not certified free: no trajectory
};
std::string toString(SmoothingStatus status);

/// Min-snap smoother settings (the "minsnap" kind).
struct MinSnapOptions {
  bool optimise_times = true;    ///< Ceres time allocation (else trapezoid times)
  int max_time_iterations = 50;  ///< L-BFGS iteration budget per solve
  double max_segment_m = 0.0;    ///< longer waypoint segments are split (a single rest-free segment
                                 ///< cannot cruise); 0 = auto, 2 vmax^2 / amax (at least S)
  double corner_cut_m = -1.0;    ///< corners chamfered by up to this [m] when the chamfer is
                                 ///< certified; < 0 = auto, 2 S; 0 = off
};

/// B-spline smoother settings (the "bspline" kind).
struct BSplineOptions {
  double spacing_m = 0.0;  ///< control point spacing along the shortcut polyline; 0 = S
};

/// How hard a curve smoother tries before it returns the polyline fallback.
struct RepairOptions {
  int max_repairs = 64;  ///< waypoint insertions (min-snap) / control point changes (B-spline)
};

struct SmoothingOptions {
  SmootherKind kind = SmootherKind::MinSnap;
  KinematicLimits limits;  ///< certified along the whole trajectory
  /// The shortcut passes before any trajectory is built (kinds other than none); shortcut.seed is
  /// the seed of the run. shortcut.margin_m < 0 = auto: 0 for the shortcut (polyline) kind, which
  /// is flown as it is, and 0.25 S before a curve, which needs room near the shortcuts.
  ShortcutOptions shortcut;
  MinSnapOptions minsnap;
  BSplineOptions bspline;
  RepairOptions repair;
  int retime_iterations = 8;      ///< min-snap, B-spline: damped per-piece passes toward the limits
  double sample_rate_hz = 100.0;  ///< trajectory.csv rate, (0, 10000] (used by the writer, echoed)
  YawMode yaw_mode = YawMode::FaceVelocity;
  double fixed_yaw_rad = 0.0;       ///< yaw for YawMode::Fixed (and purely vertical motion)
  double max_duration_s = 36000.0;  ///< above this the limits are called unreachable
  void validate() const;            ///< throws InvalidArgument naming the bad field and value
};

struct SmoothingResult {
  SmoothingStatus status = SmoothingStatus::InputUnsafe;
  SmootherKind kind = SmootherKind::MinSnap;  ///< requested smoother
  Path waypoints;                             ///< the (shortcut) waypoint path; path.csv is written from this.
                                              ///< Every edge passes one plain checkSegment call.
  Trajectory trajectory;                      ///< empty for LimitsUnreachable / InputUnsafe
  bool fallback_used = false;                 ///< trajectory is the polyline fallback (RepairFailed)
  bool certified = false;                     ///< clearance >= S certified along the whole trajectory
  double length_before_m = 0.0;               ///< input (RRT) path
  double length_after_m = 0.0;                ///< waypoint path after shortcutting / insertions
  double duration_s = 0.0;
  double trajectory_length_m = 0.0;  ///< arc length of the trajectory
  double max_speed_mps = 0.0;        ///< certified bound (within 1e-4 relative) of the largest |v|
  double max_accel_mps2 = 0.0;       ///< certified bound of the largest |a|
  double max_vertical_speed_mps = 0.0;
  double max_vertical_accel_mps2 = 0.0;
  double min_clearance_m = 0.0;  ///< smallest certified clearance at the certification queries
  int solver_iterations = 0;     ///< Ceres L-BFGS iterations (all solves)
  bool solver_converged = true;  ///< every time allocation reported convergence
  int repairs = 0;               ///< waypoints inserted / control points tightened
  std::size_t greedy_shortcuts = 0;
  std::size_t random_shortcuts = 0;
  std::uint64_t clearance_queries = 0;
  double smoothing_time_s = 0.0;  ///< wall time of smoothPath (the only non-deterministic field)
  std::uint64_t seed = 0;         ///< options.shortcut.seed
  std::string message;            ///< one line: what happened
  bool ok() const { return status == SmoothingStatus::Ok; }
};

/// The pipeline: validates options (throws InvalidArgument), needs >= 2 waypoints (throws
/// InvalidArgument otherwise), shortcuts (unless kind None), then builds, repairs and certifies
/// the trajectory of the requested kind. Deterministic for a given input, checker and seed.
SmoothingResult smoothPath(const Path& rrt_path, const CollisionChecker& checker, const SmoothingOptions& options);

}  // namespace torrt
