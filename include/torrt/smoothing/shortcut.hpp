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
  int random_iterations = 200;     ///< randomised shortcut attempts after the greedy pass
  std::uint64_t seed = 1;          ///< RNG seed of the randomised pass
  void validate() const;           ///< throws InvalidArgument naming the bad field
};

struct ShortcutResult {
  Path path;                        ///< start first, goal last; every segment certified free
  double length_before_m = 0.0;     ///< of the input path
  double length_after_m = 0.0;
  std::size_t greedy_shortcuts = 0; ///< greedy farthest-visible jumps over >= 1 dense vertex
  std::size_t random_shortcuts = 0; ///< accepted randomised shortcuts
  std::size_t segment_checks = 0;
};

/// Greedy farthest-visible shortcutting on the densified path, then seeded randomised shortcuts
/// between two random points of the path. A shortcut is taken only if checkSegment certifies it
/// with clearance >= S + margin; the input's own segments are kept as they are (the planner
/// certified them with S). Collinear vertices are dropped at the end.
ShortcutResult shortcutPath(const Path& path, const CollisionChecker& checker, const ShortcutOptions& options);

}  // namespace torrt
