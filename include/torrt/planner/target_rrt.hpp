#pragma once
// The target-oriented (goal-biased) 3D RRT of the paper, Algorithms 1-2.
#include "torrt/core/rng.hpp"
#include "torrt/planner/planner.hpp"

namespace torrt {

struct RrtOptions {
  double step_size_m = 5.0;             ///< STEER distance (paper: StepSize)
  double goal_bias = 0.1;               ///< p_g: probability that the sample is the target itself
  bool direct_connect = true;           ///< when the target is sampled, try the whole way to it if free
  int greedy_steps = 50;                ///< toward the target, up to this many StepSizes per iteration (1 = classic)
  /// Toward a random sample, up to this many StepSizes per iteration while each edge is free.
  /// 0 = auto: greedy_steps when bidirectional on an airborne map (RRT-Connect's CONNECT on both
  /// trees, which measures faster there: docs/benchmarks.md), else 1 (the paper's STEER; docs/planner.md).
  int random_steps = 0;
  int free_space_tries = 10;            ///< redraw a random sample the checker surely calls closer than S, up to this many times (0 = uniform in the box)
  bool bidirectional = false;           ///< also grow a tree from the target and connect the two (RRT-Connect style)
  std::size_t max_iterations = 1000000; ///< iteration budget
  double max_time_s = 5.0;              ///< wall-time budget [s]
  std::uint64_t seed = 1;               ///< RNG seed (the planner owns its RNG)
  void validate() const;                ///< throws InvalidArgument naming the bad field
  int randomSteps(MapKind kind) const {
    if (random_steps > 0) return random_steps;
    return bidirectional && kind == MapKind::Airborne ? greedy_steps : 1;
  }
};

class TargetRrt final : public Planner {
 public:
  TargetRrt(CheckerPtr checker, RrtOptions options);
  PlanResult solve(const Vec3& start, const Vec3& goal, const StopCondition& stop = {}) override;
  std::string name() const override { return "torrt_rrt"; }
  const RrtOptions& options() const { return options_; }

 private:
  CheckerPtr checker_;
  RrtOptions options_;
};

}  // namespace torrt
