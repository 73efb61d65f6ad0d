#pragma once
// Planner interface: options in, result out. Expected outcomes (timeout, invalid start) are
// statuses; misuse (bad options) throws InvalidArgument.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace torrt {

enum class PlanStatus {
  Solved,
  Timeout,         ///< the wall-time budget ran out
  IterationLimit,  ///< the iteration budget ran out
  Stopped,         ///< the external stop condition fired
  InvalidStart,    ///< start outside the C-space or in collision (see message)
  InvalidGoal,     ///< goal outside the C-space or in collision (see message)
};
std::string toString(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::Timeout;
  Path path;  ///< start first, goal last (empty unless Solved)
  double length_m = 0.0;
  std::size_t iterations = 0;
  std::size_t tree_size = 0;
  std::uint64_t collision_queries = 0;  ///< clearance queries made by this solve
  double planning_time_s = 0.0;
  std::uint64_t seed = 0;
  /// The iteration from which the goal tree grew too (1 with `bidirectional`), 0 if it never did.
  std::size_t goal_tree_from_iteration = 0;
  std::string message;  ///< human-readable reason for a non-solved status
  bool solved() const { return status == PlanStatus::Solved; }
};

/// Optional external termination: return true to stop (checked once per iteration).
using StopCondition = std::function<bool()>;

class Planner {
 public:
  virtual ~Planner() = default;
  virtual PlanResult solve(const Vec3& start, const Vec3& goal, const StopCondition& stop = {}) = 0;
  virtual std::string name() const = 0;
};

/// Validates a start or goal: returns an empty string if it is free, else a one-line reason
/// naming `which` ("start"/"goal"), its coordinates, and why (out of range / distance to the
/// nearest point / under the surface / on the boundary of the free space: clearance below
/// S + checker.minAdvance(), e.g. on the C-space floor of an airborne map, ground + S).
/// Coordinates are printed plus `shown_offset` (the map's offset: the user's frame, not the
/// checker's local one).
std::string describeEndpointProblem(const CollisionChecker& checker, const Vec3& p, const std::string& which,
                                    const Vec3& shown_offset = Vec3::Zero());

}  // namespace torrt
