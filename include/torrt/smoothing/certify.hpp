#pragma once
// Certified checks of a continuous trajectory: limit bounds (Bernstein enclosure, not spot samples)
// and clearance along the whole curve (a marching ball argument). See docs/smoothing.md.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/smoothing/limits.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>

namespace torrt {

/// Certified upper bound of a polynomial q(u) = sum_k c_k u^k over u in [0, 1]: the largest
/// Bernstein coefficient, refined by de Casteljau bisection until it is within `abs_tol` of the
/// largest value actually attained at a sub-interval end (so the bound is also nearly tight).
double polynomialMaxBound(const Eigen::VectorXd& coeffs_unit, double abs_tol);

/// Certified upper bounds of the limit quantities over the whole trajectory.
struct LimitBounds {
  double max_speed_mps = 0.0;            ///< max |v|
  double max_accel_mps2 = 0.0;           ///< max |a|
  double max_vertical_speed_mps = 0.0;   ///< max |v_z|
  double max_vertical_accel_mps2 = 0.0;  ///< max |a_z|
};
/// Bounds are within `rel_tol` (relative) of the true maxima.
LimitBounds trajectoryLimitBounds(const Trajectory& trajectory, double rel_tol = 1e-4);
/// The same for one piece; with `vertical` false the vertical fields are left 0 (cheaper).
LimitBounds pieceLimitBounds(const PolyPiece& piece, double rel_tol = 1e-4, bool vertical = true);

/// The smallest time stretch alpha >= 0 such that trajectory.timeScaled(alpha) meets the limits:
/// speeds scale by 1/alpha and accelerations by 1/alpha^2, so
/// alpha = max(v/vmax, sqrt(a/amax), |v_z|/vzmax, sqrt(|a_z|/azmax)) over the certified bounds.
double limitStretch(const LimitBounds& bounds, const KinematicLimits& limits);
/// True if the bounds respect the limits (with a relative slack of 1e-6 for rounding).
bool withinLimits(const LimitBounds& bounds, const KinematicLimits& limits);
/// Certified upper bound of the speed on piece `i`, over [tau0, tau1] of its local time.
double pieceSpeedBound(const PolyPiece& piece, double tau0, double tau1, double rel_tol = 1e-3);

/// Outcome of certifying clearance >= S along the continuous curve.
struct CurveCertificate {
  bool certified = false;
  PointStatus reason = PointStatus::Free;  ///< why not (TooClose / OutOfRange / BelowSurface / Uncertified)
  double t_blocked_s = 0.0;                ///< time of the first query point that failed
  std::size_t piece = 0;                   ///< piece containing t_blocked_s
  Vec3 blocked_at{Vec3::Zero()};
  double min_clearance_m = 0.0;  ///< smallest certified clearance among the query points
  std::uint64_t queries = 0;     ///< clearance queries made
};

/// Marches along each piece: at a free query point p(t0) with margin r = clearance(p(t0)) - S (and
/// r also within the C-space box), every p(t) with V (t - t0) <= r is certified, V being a
/// certified speed bound on the piece; the next query is at t0 + r / V. A margin below
/// `min_margin_m` gives Uncertified (the curve may touch the safety shell; too thin to certify).
CurveCertificate certifyTrajectory(const Trajectory& trajectory, const CollisionChecker& checker,
                                   double min_margin_m = 0.0);

}  // namespace torrt
