#pragma once
// Nearest-node search for a growing RRT tree: balanced kd-trees over the nodes added so far,
// plus a vectorised linear scan of the last (up to 256) nodes. Every 256 nodes the scanned tail
// becomes a tree, and trees of equal size merge (the logarithmic method): each node is rebuilt
// into O(log n) trees in all, and a query searches O(log n) trees and at most 256 tail nodes.
// (Up to 256 nodes the scan alone is faster than a tree.)
// Exact: the answer is the node a plain linear scan would pick, the lowest index on ties, so a
// seed gives the same tree whichever way it is searched.
#include "torrt/core/types.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace torrt::detail {

class NodeIndex {
 public:
  void add(const Vec3& p) {
    pts_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    tx_.push_back(pts_.back().c[0]);
    ty_.push_back(pts_.back().c[1]);
    tz_.push_back(pts_.back().c[2]);
    if (pts_.size() - indexed_ == kTail) addTree();
  }

  std::size_t size() const { return pts_.size(); }

  /// Index of the nearest node to q (the lowest index among equals); the index must not be empty.
  int nearest(const Vec3& q) const {
    const P qp{static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    Best best;
    for (const Range& t : trees_) search(t.lo, t.hi, qp, best);
    scanTail(qp, best);
    return static_cast<int>(best.i);
  }

 private:
  struct P {
    float c[3];
  };
  struct Best {
    float d2 = std::numeric_limits<float>::infinity();
    std::uint32_t i = 0;
  };

  // The unindexed tail, kept again as coordinate arrays: squared distances are >= 0, so their
  // float bit patterns order like the values, and an integer min reduction (which compilers
  // vectorise) finds the smallest; then the first index holding it. Its indices are all above
  // the trees', so a tie keeps the trees' answer.
  void scanTail(const P& q, Best& best) const {
    const std::size_t n = tx_.size();
    if (n == 0) return;
    bits_.resize(n);
    std::int32_t m = std::numeric_limits<std::int32_t>::max();
    for (std::size_t k = 0; k < n; ++k) {
      const float dx = tx_[k] - q.c[0], dy = ty_[k] - q.c[1], dz = tz_[k] - q.c[2];
      const float d2 = dx * dx + dy * dy + dz * dz;
      std::int32_t b;
      std::memcpy(&b, &d2, sizeof b);
      bits_[k] = b;
      m = std::min(m, b);
    }
    float md2;
    std::memcpy(&md2, &m, sizeof md2);
    if (!(md2 < best.d2)) return;
    std::size_t k = 0;
    while (bits_[k] != m) ++k;
    best.d2 = md2;
    best.i = static_cast<std::uint32_t>(indexed_ + k);
  }

  // The tail length: measured on the AHN3 and Toronto planning benchmarks, scanning up to 256
  // nodes beats searching a tree over them (and leaves of 16 beat 8).
  static constexpr std::size_t kLeaf = 16;
  static constexpr std::size_t kTail = 256;

  static float dist2(const P& a, const P& b) {
    const float dx = a.c[0] - b.c[0], dy = a.c[1] - b.c[1], dz = a.c[2] - b.c[2];
    return dx * dx + dy * dy + dz * dz;
  }
  void consider(std::uint32_t i, const P& q, Best& best) const {
    const float d2 = dist2(pts_[i], q);
    if (d2 < best.d2 || (d2 == best.d2 && i < best.i)) {
      best.d2 = d2;
      best.i = i;
    }
  }

  // Each tree covers the consecutive nodes [lo, hi); order_[lo, hi) is a subtree whose median
  // order_[mid] splits on axis_[mid] (implicit layout). Older trees are larger.
  struct Range {
    std::size_t lo, hi;
  };
  void addTree() {
    trees_.push_back({indexed_, pts_.size()});
    indexed_ = pts_.size();
    tx_.clear();
    ty_.clear();
    tz_.clear();
    while (trees_.size() >= 2 &&
           trees_[trees_.size() - 2].hi - trees_[trees_.size() - 2].lo <= trees_.back().hi - trees_.back().lo) {
      trees_[trees_.size() - 2].hi = trees_.back().hi;
      trees_.pop_back();
    }
    const Range& t = trees_.back();
    order_.resize(indexed_);
    axis_.resize(indexed_);
    for (std::size_t i = t.lo; i < t.hi; ++i) order_[i] = static_cast<std::uint32_t>(i);
    std::fill(axis_.begin() + static_cast<std::ptrdiff_t>(t.lo), axis_.end(), std::uint8_t{0});
    build(t.lo, t.hi);
  }
  void build(std::size_t lo, std::size_t hi) {
    if (hi - lo <= kLeaf) return;
    float mn[3], mx[3];
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::numeric_limits<float>::infinity();
      mx[a] = -mn[a];
    }
    for (std::size_t k = lo; k < hi; ++k)
      for (int a = 0; a < 3; ++a) {
        mn[a] = std::min(mn[a], pts_[order_[k]].c[a]);
        mx[a] = std::max(mx[a], pts_[order_[k]].c[a]);
      }
    int ax = 0;
    for (int a = 1; a < 3; ++a)
      if (mx[a] - mn[a] > mx[ax] - mn[ax]) ax = a;
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(lo),
                     order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(hi), [&](std::uint32_t a, std::uint32_t b) {
                       const float va = pts_[a].c[ax], vb = pts_[b].c[ax];
                       return va < vb || (va == vb && a < b);
                     });
    axis_[mid] = static_cast<std::uint8_t>(ax);
    build(lo, mid);
    build(mid + 1, hi);
  }
  void search(std::size_t lo, std::size_t hi, const P& q, Best& best) const {
    if (hi - lo <= kLeaf) {
      for (std::size_t k = lo; k < hi; ++k) consider(order_[k], q, best);
      return;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    const std::uint32_t m = order_[mid];
    consider(m, q, best);
    const int ax = axis_[mid];
    const float diff = q.c[ax] - pts_[m].c[ax];
    // Everything left of mid has coordinate <= the median's, everything right >= it.
    const bool left_first = diff < 0;
    if (left_first)
      search(lo, mid, q, best);
    else
      search(mid + 1, hi, q, best);
    if (diff * diff <= best.d2) {  // <=: an equally near node with a lower index may be there
      if (left_first)
        search(mid + 1, hi, q, best);
      else
        search(lo, mid, q, best);
    }
  }

  std::vector<P> pts_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint8_t> axis_;
  std::size_t indexed_ = 0;  // nodes [0, indexed_) are in trees_
  std::vector<Range> trees_;
  std::vector<float> tx_, ty_, tz_;         // pts_[indexed_, size) again, for scanTail
  mutable std::vector<std::int32_t> bits_;  // scratch for scanTail
};

}  // namespace torrt::detail
