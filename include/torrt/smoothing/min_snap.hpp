#pragma once
// Minimum-snap trajectories through waypoints (Mellinger & Kumar 2011), see docs/smoothing.md.
//
// Choice: degree 7 per segment (8 coefficients per axis). Positions are fixed at every waypoint,
// the ends are at rest (v = a = j = 0), and velocity, acceleration and jerk at the interior
// waypoints are free variables of the QP. The optimum is then C^6 at every interior joint (the
// Euler-Lagrange condition of the snap integral), in particular continuous up to snap.
//
// The fixed-time problem is solved in closed form: per segment the cost is a quadratic form
// d^T H(T) d in the endpoint derivatives d = [p0 v0 a0 j0 p1 v1 a1 j1], H(T) = T^-7 D H1 D with
// D = diag(1, T, T^2, T^3, 1, T, T^2, T^3); stationarity in the free derivatives is a block
// tridiagonal SPD system (3x3 blocks, one per interior waypoint, 3 right-hand sides x/y/z), solved
// by block Cholesky-Thomas in O(N).
#include "torrt/core/types.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace torrt {

/// The polynomial degree of every min-snap segment.
constexpr int kMinSnapDegree = 7;

/// Fixed-time min-snap through `waypoints` (>= 2, consecutive points distinct is not required)
/// with segment durations `durations_s` (size waypoints-1, each > 0). Throws InvalidArgument on a
/// size mismatch or a non-positive duration. `cost` receives the total snap cost sum_i int |p''''|^2.
Trajectory minSnapFixedTime(const Path& waypoints, const std::vector<double>& durations_s, double* cost = nullptr);

/// Total snap cost of the fixed-time optimum and its gradient d cost / d T_i (envelope theorem).
double minSnapCostAndGradient(const Path& waypoints, const std::vector<double>& durations_s,
                              std::vector<double>* gradient);

/// Result of the time allocation.
struct TimeAllocation {
  std::vector<double> durations_s;
  int iterations = 0;      ///< L-BFGS iterations (Ceres GradientProblemSolver)
  bool converged = false;  ///< Ceres reported CONVERGENCE
  double initial_cost = 0.0;
  double final_cost = 0.0;  ///< snap + rho * sum T
  std::string message;      ///< Ceres' termination message
};

/// Segment times minimising J(T) = snap(T) + rho * sum_i T_i over log-times with Ceres (L-BFGS,
/// analytic gradient), starting from `initial_s`. rho is set so that `initial_s` is already optimal
/// in overall scale (rho = 7 snap(T0) / sum T0); the optimiser then redistributes time between
/// segments. The overall scale is re-set afterwards by the limits (see smoother.hpp), which is
/// exact because the fixed-time optimum is homogeneous under uniform time scaling.
TimeAllocation allocateMinSnapTimes(const Path& waypoints, const std::vector<double>& initial_s,
                                    int max_iterations = 50);

}  // namespace torrt
