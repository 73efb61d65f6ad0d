#pragma once
// The desired state over time (eq. 5) that the simulator asks the controller to track.
#include "torrt/trajectory/flat_state.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <functional>
#include <vector>

namespace torrt {

/// A desired trajectory. evaluate() must be defined for every t and returns a state with t_s = t;
/// before startTime() and after endTime() implementations hold the end point (zero velocity,
/// acceleration and yaw rate).
class TrajectoryReference {
 public:
  virtual ~TrajectoryReference() = default;
  virtual FlatState evaluate(double t_s) const = 0;
  virtual double startTime() const = 0;
  virtual double endTime() const = 0;
};

/// Interpolates samples (e.g. the rows of trajectory.csv): cubic Hermite on position (with the given velocities; the
/// velocity is its derivative), linear in acceleration, cubic Hermite on yaw (with the yaw rates, yaw unwrapped between
/// rows). Throws InvalidArgument if fewer than one sample, times are not strictly increasing, or a value is not finite.
class SampledTrajectory : public TrajectoryReference {
 public:
  explicit SampledTrajectory(std::vector<FlatState> samples);
  FlatState evaluate(double t_s) const override;
  double startTime() const override { return samples_.front().t_s; }
  double endTime() const override { return samples_.back().t_s; }
  const std::vector<FlatState>& samples() const { return samples_; }

 private:
  std::vector<FlatState> samples_;
};

/// An analytic trajectory given as a function on [start, end] (tests, examples); outside the
/// interval the end states are held with zero velocity and acceleration.
class FunctionTrajectory : public TrajectoryReference {
 public:
  FunctionTrajectory(std::function<FlatState(double)> f, double start_s, double end_s);
  FlatState evaluate(double t_s) const override;
  double startTime() const override { return start_s_; }
  double endTime() const override { return end_s_; }

 private:
  std::function<FlatState(double)> f_;
  double start_s_, end_s_;
};

/// A Trajectory (piecewise polynomial, min-snap, B-spline, ...) as a reference: exact
/// derivatives, yaw by the trajectory's yaw rule. Keeps its own copy of the trajectory.
class PolynomialReference : public TrajectoryReference {
 public:
  explicit PolynomialReference(Trajectory trajectory);
  FlatState evaluate(double t_s) const override;
  double startTime() const override { return 0.0; }
  double endTime() const override { return trajectory_.duration(); }

 private:
  Trajectory trajectory_;
};

}  // namespace torrt
