#pragma once
// "Up-sample optimisation" of the paper (test case 2): densify the RRT path, then remove its
// detours by shortcuts the checker certifies free.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"

#include <cstddef>
#include <cstdint>

namespace torrt {

/// Splits every segment into equal pieces no longer than spacing_m (> 0). Vertices are kept.
Path densifyPath(const Path& path, double spacing_m);

struct ShortcutOptions {
  double densify_spacing_m = 0.0;  ///< up-sampling step [m]; 0 = auto, S
  double margin_m = -1.0;          ///< clearance a new shortcut must keep beyond S [m]; < 0 = auto, 0.25 S.
                                   ///< The margin leaves the smoothers room to certify a curve near it.
  int random_iterations = 100;     ///< randomised shortcut attempts per pass, after its greedy sweep
  std::uint64_t seed = 1;          ///< RNG seed of pass 0; pass k uses seed + k
  int passes = 3;                  ///< at most this many passes, in [1, 100]; each runs on the last
                                   ///< one's path and they stop once a pass shortens it by <= 0.1 %
  void validate() const;           ///< throws InvalidArgument naming the bad field
};

struct ShortcutResult {
  Path path;                     ///< start first, goal last; every segment certified free
  double length_before_m = 0.0;  ///< of the input path
  double length_after_m = 0.0;
  std::size_t greedy_shortcuts = 0;  ///< greedy farthest-visible jumps over >= 1 dense vertex
  std::size_t random_shortcuts = 0;  ///< accepted randomised shortcuts
  std::size_t segment_checks = 0;
  int passes = 0;  ///< passes run
};

/// Shortcut passes. One pass: greedy farthest-visible shortcutting on the densified path, then
/// seeded randomised shortcuts between two random points of the path, then a greedy sweep over
/// the remaining vertices. A shortcut is taken only if checkSegment certifies it with clearance
/// >= S + margin; the input's own segments are kept as they are (the planner certified them with
/// S). Collinear vertices are dropped. Pass k (seed + k) runs on pass k-1's path, while the last
/// pass shortened the path by more than 0.1 % and fewer than `passes` have run. Counters add up
/// over the passes; deterministic for a given input, checker and seed.
ShortcutResult shortcutPath(const Path& path, const CollisionChecker& checker, const ShortcutOptions& options);

}  // namespace torrt
