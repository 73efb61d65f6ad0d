#pragma once
// The desired state over time (eq. 5) that the simulator asks the controller to track.
#include "torrt/dynamics/quadrotor.hpp"
#include "torrt/smoothing/trajectory.hpp"

#include <functional>
#include <vector>

namespace torrt {

/// A desired trajectory. evaluate() must be defined for every t; before startTime() and after
/// endTime() implementations hold the end point (zero velocity and acceleration).
class TrajectoryReference {
 public:
  virtual ~TrajectoryReference() = default;
  virtual TraState evaluate(double t_s) const = 0;
  virtual double startTime() const = 0;
  virtual double endTime() const = 0;
};

/// One row of trajectory.csv.
struct ReferenceSample {
  double t_s = 0.0;
  TraState state;
};

/// Interpolates samples: cubic Hermite on position (with the given velocities; the velocity is
/// its derivative), linear in acceleration, cubic Hermite on yaw (with the yaw rates, yaw
/// unwrapped between rows). Throws InvalidArgument if fewer than one sample, times are not
/// strictly increasing, or a value is not finite.
class SampledTrajectory : public TrajectoryReference {
 public:
  explicit SampledTrajectory(std::vector<ReferenceSample> samples);
  TraState evaluate(double t_s) const override;
  double startTime() const override { return samples_.front().t_s; }
  double endTime() const override { return samples_.back().t_s; }
  const std::vector<ReferenceSample>& samples() const { return samples_; }

 private:
  std::vector<ReferenceSample> samples_;
};

/// An analytic trajectory given as a function on [start, end] (tests, examples); outside the
/// interval the end states are held with zero velocity and acceleration.
class FunctionTrajectory : public TrajectoryReference {
 public:
  FunctionTrajectory(std::function<TraState(double)> f, double start_s, double end_s);
  TraState evaluate(double t_s) const override;
  double startTime() const override { return start_s_; }
  double endTime() const override { return end_s_; }

 private:
  std::function<TraState(double)> f_;
  double start_s_, end_s_;
};

/// A smoothing/ Trajectory (piecewise polynomial, min-snap, B-spline, ...) as a reference: exact
/// derivatives, yaw by the trajectory's yaw rule. Keeps its own copy of the trajectory.
class PolynomialReference : public TrajectoryReference {
 public:
  explicit PolynomialReference(Trajectory trajectory);
  TraState evaluate(double t_s) const override;
  double startTime() const override { return 0.0; }
  double endTime() const override { return trajectory_.duration(); }

 private:
  Trajectory trajectory_;
};

}  // namespace torrt
