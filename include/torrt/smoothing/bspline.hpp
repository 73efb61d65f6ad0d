#pragma once
// Cubic B-spline curves ("B-spline optimisation" of the paper, test case 3); the smoother that
// fits, retimes and repairs them is the pipeline's "bspline" kind (smoother.hpp).
#include "torrt/core/types.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <vector>

namespace torrt {

/// Uniform cubic B-spline with the given control points (>= 4), one polynomial piece per span of
/// duration `span_duration_s`. Span k uses control points k..k+3:
///   P(u) = [(1-u)^3 Q0 + (3u^3 - 6u^2 + 4) Q1 + (-3u^3 + 3u^2 + 3u + 1) Q2 + u^3 Q3] / 6.
/// Repeating an end point three times makes the curve start (end) there at rest with zero
/// acceleration; a point repeated three times inside is passed through at rest. Each span lies in
/// the convex hull of its four control points.
Trajectory uniformCubicBSpline(const Path& control_points, double span_duration_s);

/// Non-uniform cubic B-spline in time: knot intervals are durations. `knot_intervals_s` has
/// control_points.size() + 3 entries (> 0): knots t_0 = 0, t_{i+1} = t_i + knot_intervals_s[i].
/// The curve is defined on [t_3, t_{n}] (n = number of control points), one piece per interval
/// there, C2 at every knot for any spacing, and span k still lies in the convex hull of control
/// points k..k+3. Equal intervals give uniformCubicBSpline. Pieces are converted to power form by
/// de Boor evaluation at four points per span.
Trajectory cubicBSpline(const Path& control_points, const std::vector<double>& knot_intervals_s);

}  // namespace torrt
