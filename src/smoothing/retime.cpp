#include "smoothing/curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace torrt::detail {

namespace {

// Damping of the retiming passes (measured on AHN3: 0.5 beats 0.7 and 0.3 overall).
constexpr double kRetimeExponent = 0.5;

}  // namespace

Trajectory fitToLimits(const Trajectory& traj, const KinematicLimits& limits, double* alpha_out) {
  const double alpha = limitStretch(trajectoryLimitBounds(traj), limits) * (1.0 + 1e-7);
  if (alpha_out) *alpha_out = alpha;
  if (!(alpha > 0.0) || !std::isfinite(alpha)) return traj;  // stationary curve: nothing to scale
  return traj.timeScaled(alpha);
}

// Time ratios chosen for smoothness ignore the limits: after the uniform stretch only the fastest
// piece touches a limit and the rest fly slower than allowed. Each pass moves every piece toward
// using its limits: T_i *= (r_i / r_max)^0.5 with r_i = the piece's own stretch factor (limitStretch
// of its certified bounds) relative to the largest. The flight after the uniform stretch lasts
// r_max * sum T; the best durations seen are kept, so retiming can only shorten the flight (a pass
// can make it worse on badly conditioned time ratios). The final stretch (fitToLimits) still
// guarantees the limits; this only improves the duration.
std::vector<double> retimeToLimits(const TimedCurve& curve, std::vector<double> t, const KinematicLimits& limits,
                                   int iterations) {
  const bool vertical = limits.hasVerticalLimits();
  std::vector<double> best_t = t;
  double best_duration = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= iterations; ++it) {
    const Trajectory traj = curve(t);
    std::vector<double> r(t.size());
    double r_max = 0.0, sum_t = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      r[i] = limitStretch(pieceLimitBounds(traj.pieces()[i], 1e-2, vertical), limits);
      r_max = std::max(r_max, r[i]);
      sum_t += t[i];
    }
    if (!(r_max > 0.0) || !std::isfinite(r_max)) break;
    const double duration = r_max * sum_t;
    if (duration < best_duration) {
      best_duration = duration;
      best_t = t;
    }
    if (it == iterations) break;
    bool changed = false;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double f = std::pow(std::clamp(r[i] / r_max, 0.25, 1.0), kRetimeExponent);
      if (f < 0.98) changed = true;
      t[i] *= f;
    }
    if (!changed) break;
  }
  return best_t;
}

bool settleCurve(Trajectory traj, const CollisionChecker& checker, double max_duration_s, const std::string& what,
                 const std::string& piece_name, CurveOutcome& out, CurveCertificate* certificate) {
  if (traj.duration() > max_duration_s) {
    out.too_long = true;
    out.why = tooLongWhy(traj.duration(), max_duration_s);
    return true;
  }
  const CurveCertificate cert = certifyTrajectory(traj, checker);
  if (certificate) *certificate = cert;
  if (cert.certified) {
    out.certified = true;
    out.trajectory = std::move(traj);
    out.min_clearance_m = cert.min_clearance_m;
    return true;
  }
  out.why = what + " not certified: " + toString(cert.reason) + " at t=" + num(cert.t_blocked_s) + " s (" +
            formatVec(cert.blocked_at) + "), " + piece_name + " " + std::to_string(cert.piece);
  return false;
}

}  // namespace torrt::detail
