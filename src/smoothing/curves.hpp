#pragma once
// Internal: the two curve smoothers of the pipeline (min-snap, B-spline) and the steps they share:
// the retiming toward the limits, the uniform stretch onto them and the certify-or-repair step.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/smoothing/certify.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <algorithm>
#include <functional>
#include <sstream>
#include <cmath>
#include <string>
#include <vector>

namespace torrt::detail {

/// A number for a one-line message (10 significant digits).
inline std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

/// Why a trajectory longer than max_duration_s is refused. Its duration is stated when it is a
/// plausible one; a time allocation that ran away (a segment too short or too sharp to time, e.g.
/// one that starts on the boundary of the free space) is said so, not reported as 1e43 s.
inline std::string tooLongWhy(double duration_s, double max_duration_s) {
  const double plausible_s = std::max(10.0 * max_duration_s, 1e5);
  if (std::isfinite(duration_s) && duration_s <= plausible_s)
    return "meeting the limits needs " + num(duration_s) + " s > max_duration_s " + num(max_duration_s);
  return "meeting the limits needs more than " + num(plausible_s) + " s > max_duration_s " + num(max_duration_s) +
         ": the time allocation diverged (a segment too short or too sharp to time)";
}

/// What a curve smoother produced: a certified curve, or why not.
struct CurveOutcome {
  bool certified = false;
  bool too_long = false;  ///< meeting the limits needs more than max_duration_s
  Trajectory trajectory;  ///< the certified curve
  Path waypoints;         ///< the polyline the curve was built on
  double min_clearance_m = 0.0;
  std::string why;  ///< the last failure, for the result message
};

/// Uniformly stretches time so the certified bounds meet the limits (exact for polynomials:
/// velocity scales 1/alpha, acceleration 1/alpha^2). The tiny extra factor absorbs rounding.
Trajectory fitToLimits(const Trajectory& trajectory, const KinematicLimits& limits, double* alpha_out = nullptr);

/// Builds the curve with one polynomial piece per duration.
using TimedCurve = std::function<Trajectory(const std::vector<double>& durations_s)>;

/// Damped per-piece retiming (min-snap segments, B-spline spans): the returned durations give the
/// shortest flight, after the uniform stretch onto the limits, among `iterations` passes from
/// `durations_s`. See retime.cpp.
std::vector<double> retimeToLimits(const TimedCurve& curve, std::vector<double> durations_s,
                                   const KinematicLimits& limits, int iterations);

/// The step after building a curve: too long for max_duration_s (out.too_long), certified along its
/// whole length (out.certified, out.trajectory) or neither (out.why names `what`, the failing
/// `piece_name` and where). Returns true when the curve is settled (too long or certified).
bool settleCurve(Trajectory trajectory, const CollisionChecker& checker, double max_duration_s, const std::string& what,
                 const std::string& piece_name, CurveOutcome& out, CurveCertificate* certificate);

/// Min-snap through the chamfered shortcut polyline, with time allocation, retiming and repairs
/// (min_snap_smoother.cpp). Adds its solver numbers and repairs to `res`.
CurveOutcome minSnapCurve(const Path& shortcut_path, const CollisionChecker& checker, const SmoothingOptions& opt,
                          SmoothingResult& res);

/// Cubic B-spline in time on the densified polyline, with retiming and repairs (bspline_smoother.cpp).
CurveOutcome bsplineCurve(const Path& waypoints, const CollisionChecker& checker, const SmoothingOptions& opt,
                          SmoothingResult& res);

}  // namespace torrt::detail
