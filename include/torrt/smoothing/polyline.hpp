#pragma once
// The polyline time parameterisation: the trajectory of the "none" and "shortcut" smoothers, and
// the certified fallback of the curve smoothers.
#include "torrt/core/types.hpp"
#include "torrt/smoothing/limits.hpp"
#include "torrt/trajectory/trajectory.hpp"

namespace torrt {

/// Rest-to-rest motion along the polyline: per segment a trapezoidal (or triangular) speed profile
/// at the largest speed and acceleration the limits allow along that segment's direction (the
/// vertical limits divided by |u_z|). Every position lies on the polyline. Collinear consecutive
/// segments are flown as one (no stop at a vertex that is not a corner).
Trajectory polylineTrajectory(const Path& waypoints, const KinematicLimits& limits);

}  // namespace torrt
