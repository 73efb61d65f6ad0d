#pragma once
// The airborne below-surface rule. An airborne scan samples surfaces from above, so the space
// below every sampled point is solid: the obstacle set is the union of the vertical columns
// under the points. For a query p, the distance to the columns of the points at or above p's
// height is their horizontal distance; this grid keeps the highest point of each cell and a
// max-pyramid over it, so "the horizontal distance to the nearest cell whose top is >= p.z" is a
// best-first search. Using the cell rectangle instead of the point makes it a lower bound.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

namespace torrt {

class HeightField {
 public:
  HeightField(const std::vector<Vec3f>& points, const Aabb& bounds, double cell_m);
  /// The surface grid every backend builds for an airborne map: cell `height_cell_m`, or S / 8
  /// and at least 5 cm; none for a full3d map.
  static std::optional<HeightField> forChecker(const PointCloudMap& map, const CheckerOptions& opt);

  /// Lower bound on the horizontal distance from p to any point with z >= p.z, or `cap` if there
  /// is none closer than cap.
  double horizontalDistanceAbove(const Vec3& p, double cap) const;
  /// Lower bound on the 3D distance from p to the obstacle set itself, the union of the
  /// columns below the points, or `cap` if nothing is closer. Best-first over the pyramid with a
  /// node bound of hypot(horizontal distance to the node, p.z - highest top in it): a point's
  /// column lies inside its cell's rectangle and below the cell's top. At most a cell diagonal
  /// below the exact distance. Stops early and returns 0 (still a lower bound) as soon as the
  /// distance is known to be below `reject_below`.
  double columnDistance(const Vec3& p, double cap, double reject_below = 0.0) const;
  /// True if a point at or above p.z lies within two cells horizontally (p is under the surface).
  bool below(const Vec3& p) const;
  /// Prepares surelyWithin(): for each cell, the height below which every point of the cell is
  /// closer than s to some column (a grey-scale dilation of the cell maxima).
  void prepareSurelyWithin(double s);
  /// True only if p is certainly closer than s (as prepared) to the columns: one lookup.
  bool surelyWithin(const Vec3& p) const {
    if (within_.empty()) return false;
    const double fx = (p.x() - x0_) * within_inv_span_, fy = (p.y() - y0_) * within_inv_span_;
    if (!(fx >= 0 && fy >= 0 && fx < within_nx_ && fy < within_ny_)) return false;
    return p.z() <
           within_[static_cast<std::size_t>(fy) * static_cast<std::size_t>(within_nx_) + static_cast<std::size_t>(fx)];
  }
  double cellSize() const { return cell_; }
  std::size_t cells() const { return static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_); }

 private:
  struct Level {
    int nx = 0, ny = 0;
    int shift = 1;                    // stored in blocks of 2^shift x 2^shift nodes (row-major inside a block)
    int bw = 0;                       // blocks per row
    std::vector<float> top;           // max z in the node, -inf when empty (also the padding to whole blocks)
    double x0 = 0, y0 = 0, span = 1;  // node (i, j) covers [x0 + i span, x0 + (i+1) span) x ...
    std::size_t index(int i, int j) const {
      const int m = (1 << shift) - 1;
      return ((static_cast<std::size_t>(j >> shift) * static_cast<std::size_t>(bw) +
               static_cast<std::size_t>(i >> shift))
              << (2 * shift)) |
             static_cast<std::size_t>(((j & m) << shift) | (i & m));
    }
    float at(int i, int j) const { return top[index(i, j)]; }
    /// Block (i, j): with shift 1 the four children (2i + (k & 1), 2j + (k >> 1)) of node (i, j)
    /// of the level above; with shift 2 the 4 x 4 grandchildren, row by row.
    const float* block(int i, int j) const {
      return top.data() + ((static_cast<std::size_t>(j) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(i))
                           << (2 * shift));
    }
    /// Squared horizontal distance from (px, py) to node (i, j)'s rectangle.
    double gap2(int i, int j, double px, double py) const {
      double gx, gy;
      gaps2(x0, span, i, 1, px, &gx);
      gaps2(y0, span, j, 1, py, &gy);
      return gx + gy;
    }
  };
  /// Squared distances from coordinate v to the n consecutive intervals [o + c h, o + (c + 1) h),
  /// c = first, first + 1, ... (0 inside), into out[0, n).
  static void gaps2(double o, double h, int first, int n, double v, double* out) {
    for (int k = 0; k < n; ++k) {
      const double lo = o + (first + k) * h;
      const double g = std::max(std::max(lo - v, 0.0), v - (lo + h));
      out[k] = g * g;
    }
  }
  /// Squared lower bound from height pz to every column under `top` within horizontal squared
  /// distance gap2; infinite for an empty node (top = -inf).
  static double withTop(double gap2, float top, double pz) {
    const double dz = std::max(0.0, pz - double(top));
    return gap2 + dz * dz;
  }
  /// Squared lower bound from p to every column inside node (i, j) of L; infinite when empty.
  static double bound2(const Level& L, int i, int j, const Vec3& p) {
    return withTop(L.gap2(i, j, p.x(), p.y()), L.at(i, j), p.z());
  }
  /// A leaf bound m found: the best so far if nearer; true once it is below sqrt(reject2).
  static bool takeLeaf(double m, double reject2, double& best2) {
    if (m >= best2) return false;
    best2 = m;
    return best2 < reject2;
  }
  void search(int level, int i, int j, double px, double py, double pz, double& best) const;
  /// True once a leaf closer than sqrt(reject2) is found.
  bool searchColumns(int level, int i, int j, const Vec3& p, double reject2, double& best2) const;
  /// The nearest squared bound among the 16 leaves of block (i, j) of level 0 (under level-2 node (i, j)).
  double leafBlockBound2(int i, int j, const Vec3& p) const;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  int local_level_ = 0;        // columnDistance starts on this level around p
  std::vector<Level> levels_;  // levels_[0] is the finest
  std::vector<float> within_;  // surelyWithin() heights per cell
  int within_nx_ = 0, within_ny_ = 0;
  double within_inv_span_ = 1.0;
};

/// The distance to the obstacle set from d3, a lower bound of the distance to the points:
/// min(d3, the grid's horizontal distance to the points at or above p), or d3 without a grid (full3d).
inline double withColumns(const std::optional<HeightField>& heights, const Vec3& p, double d3) {
  return heights ? std::min(d3, heights->horizontalDistanceAbove(p, d3)) : d3;
}

}  // namespace torrt
