#pragma once
// A precomputed distance-grid backend (a DistanceBackend) for the map-representation comparison:
// a voxel grid of edge h over the map bounds marks the cells holding a point, and an exact
// Euclidean distance transform gives, for every cell centre c, the distance e(c) to the nearest
// occupied cell centre. A map point q lies in an occupied cell o, so for p in the cell of centre
// c:  |p - q| >= |c - o| - |p - c| - |q - o| >= e(c) - |p - c| - h sqrt(3)/2 (>= e(c) - h sqrt(3)),
// the certified clearance this backend returns (a lower bound, O(1) per query). The checker adds
// the airborne column rule.
#include "torrt/collision/collision_checker.hpp"

#include <cstddef>
#include <memory>

namespace torrt {

struct DistanceGridOptions {
  double cell_m = 0.0;                ///< grid edge h [m]; 0 = auto (S / 6)
  std::size_t max_cells = 200000000;  ///< refuse finer grids (memory: 4 bytes per cell)
  void validate() const;              ///< throws InvalidArgument naming the bad field
};

/// A CollisionChecker over the distance grid, with the grid's statistics (memoryBytes() is the
/// grid's storage).
class DistanceGridChecker : public CollisionChecker {
 public:
  DistanceGridChecker(CollisionChecker checker, double cell_m)
      : CollisionChecker(std::move(checker)), cell_m_(cell_m) {}
  double cellSize() const { return cell_m_; }

 private:
  double cell_m_;
};

/// Builds the grid and its distance transform. Throws InvalidArgument for a null map, bad options
/// or a grid of more than max_cells cells.
std::shared_ptr<const DistanceGridChecker> makeDistanceGridChecker(MapPtr map, const CheckerOptions& options,
                                                                   const DistanceGridOptions& grid_options = {});

}  // namespace torrt
