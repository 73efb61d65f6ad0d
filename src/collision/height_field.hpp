#pragma once
// The airborne below-surface rule. An airborne scan samples surfaces from above, so the space
// below every sampled point is solid: the obstacle set is the union of the vertical columns
// under the points. For a query p, the distance to the columns of the points at or above p's
// height is their horizontal distance; this grid keeps the highest point of each cell and a
// max-pyramid over it, so "the horizontal distance to the nearest cell whose top is >= p.z" is a
// best-first search. Using the cell rectangle instead of the point makes it a lower bound.
#include "torrt/core/types.hpp"

#include <vector>

namespace torrt {

class HeightField {
 public:
  HeightField(const std::vector<Vec3f>& points, const Aabb& bounds, double cell_m);

  /// Lower bound on the horizontal distance from p to any point with z >= p.z, or `cap` if there
  /// is none closer than cap.
  double horizontalDistanceAbove(const Vec3& p, double cap) const;
  /// True if a point at or above p.z lies within two cells horizontally (p is under the surface).
  bool below(const Vec3& p) const;
  double cellSize() const { return cell_; }
  std::size_t cells() const { return static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_); }

 private:
  struct Level {
    int nx = 0, ny = 0;
    std::vector<float> top;  // max z in the node; -inf when empty
  };
  void search(int level, int i, int j, double px, double py, double pz, double& best) const;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<Level> levels_;  // levels_[0] is the finest
};

}  // namespace torrt
