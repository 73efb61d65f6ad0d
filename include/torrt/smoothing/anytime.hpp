#pragma once
// Anytime path shortening after a first solution: seeded restarts of the planner, each path
// shortcut in passes, the shortest certified path kept (docs/planner.md, "Anytime shortening").
#include "torrt/planner/target_rrt.hpp"

#include <cstddef>

namespace torrt {

struct AnytimeOptions {
  double time_s = 1.0;          ///< wall-time budget after the first solution [s] (> 0)
  std::size_t max_rounds = 0;   ///< restarts at most (0 = as many as the budget allows)
  int shortcut_passes = 15;     ///< shortcut passes per path, in [1, 100]
  int random_iterations = 300;  ///< randomised shortcut attempts per pass
  void validate() const;        ///< throws InvalidArgument naming the bad field
};

struct AnytimeResult {
  Path path;                     ///< the shortest certified path found (start first, goal last)
  double first_length_m = 0.0;   ///< of the planner's first path
  double final_length_m = 0.0;   ///< of `path`
  double final_found_s = 0.0;    ///< when `path` was found, seconds after the optimisation began
  std::size_t rounds = 0;        ///< restarts that ran (solved or not)
  std::size_t improvements = 0;  ///< times a shorter path replaced the best
};

/// Shortens `first` (a solved result of TargetRrt with `rrt` on `checker`): round 0 shortcuts it;
/// round k >= 1 solves again with two trees and seed rrt.seed + 1000003 k (two trees: faster
/// solves, so more homotopy classes tried in the budget), shortcuts that path, and keeps it if it
/// is shorter. Every kept path is re-certified edge by edge with checkSegment. A shortcut pass
/// cannot leave the homotopy class its tree chose; a new tree can. Deterministic when
/// max_rounds ends the run before the time budget does.
AnytimeResult shortenAnytime(const CheckerPtr& checker, const RrtOptions& rrt, const PlanResult& first,
                             const AnytimeOptions& options);

}  // namespace torrt
