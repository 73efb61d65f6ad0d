#pragma once
// Cubic B-spline smoothing ("B-spline optimisation" of the paper, test case 3) and the polyline
// time parameterisation used when no smoothing curve is wanted.
#include "torrt/core/types.hpp"
#include "torrt/smoothing/certify.hpp"
#include "torrt/smoothing/trajectory.hpp"

namespace torrt {

/// Uniform cubic B-spline with the given control points (>= 4), one polynomial piece per span of
/// duration `span_duration_s`. Span k uses control points k..k+3:
///   P(u) = [(1-u)^3 Q0 + (3u^3 - 6u^2 + 4) Q1 + (-3u^3 + 3u^2 + 3u + 1) Q2 + u^3 Q3] / 6.
/// Repeating an end point three times makes the curve start (end) there at rest with zero
/// acceleration; a point repeated three times inside is passed through at rest. Each span lies in
/// the convex hull of its four control points.
Trajectory uniformCubicBSpline(const Path& control_points, double span_duration_s);

/// Rest-to-rest motion along the polyline: per segment a trapezoidal (or triangular) speed profile
/// at the largest speed and acceleration the limits allow along that segment's direction (the
/// vertical limits divided by |u_z|). Every position lies on the polyline.
Trajectory polylineTrajectory(const Path& waypoints, const KinematicLimits& limits);

}  // namespace torrt
