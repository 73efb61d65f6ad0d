#pragma once
// A coarse, complete-at-resolution reference search: A* on a 26-connected lattice whose every
// node is checkPoint-free and every edge checkSegment-certified. It proves a query feasible (its
// path is a certified path) and gives a reference length; it is not meant to be fast.
// Also: seeded generation of feasible query sets for tests and benchmarks.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"

#include <cstdint>
#include <vector>

namespace torrt {

struct GridSearchResult {
  bool found = false;
  Path path;  ///< start, lattice nodes, goal (certified edges)
  double length_m = 0;
  std::size_t expanded = 0;
};

/// A* from start to goal on a lattice of spacing cell_m anchored at start. The start and goal are
/// connected to lattice nodes within one cell by certified segments. max_nodes bounds the work.
GridSearchResult gridSearch(const CollisionChecker& checker, const Vec3& start, const Vec3& goal, double cell_m,
                            std::size_t max_nodes = 2000000);

struct Query {
  Vec3 start, goal;
  double reference_length_m = 0;  ///< length of the grid-search proof path
};

/// `count` queries with both ends free, at least min_distance_m apart, each proven feasible by
/// gridSearch at cell_m. Deterministic for a seed. Stops after max_attempts candidate pairs.
std::vector<Query> feasibleQueries(const CollisionChecker& checker, std::size_t count, double min_distance_m,
                                   double cell_m, std::uint64_t seed, std::size_t max_attempts = 2000);

}  // namespace torrt
