#pragma once
// The target-oriented (goal-biased) 3D RRT of the paper, Algorithms 1-2.
#include "torrt/core/rng.hpp"
#include "torrt/planner/planner.hpp"

#include <string>

namespace torrt {

/// Iterations the automatic mode gives the one tree before the goal tree joins (docs/planner.md).
inline constexpr std::size_t kAutoGoalTreeAfter = 2000;

/// The defaults are the automatic mode (RrtAlgorithm::Auto); withAlgorithm() sets the others.
struct RrtOptions {
  double step_size_m = 5.0;    ///< STEER distance (paper: StepSize)
  double goal_bias = 0.1;      ///< p_g: probability that the sample is the target itself
  bool direct_connect = true;  ///< when the target is sampled, try the whole way to it if free
  int greedy_steps = 50;       ///< toward the target, up to this many StepSizes per iteration (1 = classic)
  /// Toward a random sample, up to this many StepSizes per iteration while each edge is free.
  /// 0 = auto: greedy_steps when bidirectional on an airborne map (RRT-Connect's CONNECT on both
  /// trees, which measures faster there: docs/benchmarks.md), else 1 (the paper's STEER; docs/planner.md).
  int random_steps = 0;
  int free_space_tries = 10;   ///< redraw a random sample the checker surely calls closer than S, up to this many times
                               ///< (0 = uniform in the box)
  bool bidirectional = false;  ///< also grow a tree from the target and connect the two (RRT-Connect style)
  /// One tree only: after this many iterations without a path, also grow the goal tree (from the
  /// next iteration on, as with `bidirectional`; the start tree is kept). 0 = never (one tree to
  /// the end). Decided by the iteration count alone, so a seed gives the same path on any machine.
  std::size_t goal_tree_after = kAutoGoalTreeAfter;
  std::size_t max_iterations = 1000000;  ///< iteration budget
  double max_time_s = 5.0;               ///< wall-time budget [s]
  std::uint64_t seed = 1;                ///< RNG seed (the planner owns its RNG)
  void validate() const;                 ///< throws InvalidArgument naming the bad field
  /// StepSizes toward a random sample with one tree (two_trees = false) or with two.
  int randomSteps(MapKind kind, bool two_trees) const {
    if (random_steps > 0) return random_steps;
    return two_trees && kind == MapKind::Airborne ? greedy_steps : 1;
  }
  int randomSteps(MapKind kind) const { return randomSteps(kind, bidirectional); }
};

/// The planner variants torrt_plan offers (--algorithm); docs/planner.md lists what each turns on.
enum class RrtAlgorithm {
  Auto,           ///< one target-oriented tree; the goal tree joins after kAutoGoalTreeAfter iterations
  OneTree,        ///< one tree to the end, with the free-space sampling and greedy steps
  Bidirectional,  ///< two trees from the first iteration
  Paper,          ///< Algorithms 1-2 as stated: one tree, uniform samples, one StepSize per extension
};
std::string toString(RrtAlgorithm a);
/// "auto" | "one-tree" | "bidirectional" | "paper"; throws InvalidArgument naming `what` otherwise.
RrtAlgorithm parseRrtAlgorithm(const std::string& s, const std::string& what);
/// `base` with the fields that define `a` set (bidirectional, goal_tree_after, and for Paper
/// free_space_tries = 0, greedy_steps = random_steps = 1); budgets, seed, step and p_g are kept.
RrtOptions withAlgorithm(RrtOptions base, RrtAlgorithm a);
/// One sentence for reports: which trees grew in a solve with variant `a`, and why.
std::string algorithmNote(RrtAlgorithm a, const RrtOptions& options, const PlanResult& result);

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
