#pragma once
// Internal: a tree of certified nodes for the target-oriented RRT (Algorithms 1-2): NEARESTNODE,
// EXTEND (STEER one StepSize at a time while the edges are certified free) and the exact final
// connection to a known node. Every node stores its clearance, so an edge check from it saves a
// query.
#include "planner/node_index.hpp"
#include "torrt/collision/collision_checker.hpp"

#include <cstdint>
#include <vector>

namespace torrt::detail {

struct RrtNode {
  Vec3 p;
  int parent;        ///< -1 for the root
  double clearance;  ///< the checker's clearance(p)
};

enum class ExtendStatus {
  Reached,   ///< x itself is in the tree (added, or already there)
  Advanced,  ///< one or more steps toward x were added, x not reached
  Trapped,   ///< the first step was blocked: nothing added
};

struct Extension {
  ExtendStatus status = ExtendStatus::Trapped;
  int last = -1;  ///< the newest node added, -1 if none
};

class RrtTree {
 public:
  /// A tree holding only `root`; its clearance query, like every later one, is added to `queries`.
  RrtTree(const CollisionChecker& checker, const Vec3& root, std::uint64_t& queries);

  std::size_t size() const { return nodes_.size(); }
  const RrtNode& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  const RrtNode& root() const { return nodes_.front(); }
  int nearest(const Vec3& x) const { return index_.nearest(x); }
  /// The path root ... node i.
  Path branch(int i) const;

  /// STEER from node i toward x, one `step` at a time, up to max_steps edges, while each edge is
  /// certified free. x_clearance: x's clearance if x is a node (the target, the other tree's
  /// newest), else negative.
  Extension extend(int i, const Vec3& x, double x_clearance, int max_steps, double step);
  /// The exact connection from node i to p, a node whose clearance is known.
  bool connects(int i, const RrtNode& p) const;

  // Toward the other tree's root (fixed) from a given node every check repeats exactly, so a
  // node from which the direct connection failed, or whose first greedy step was blocked, is
  // not tried again: the same answers, without their queries.
  int direct_failed = -1;
  int greedy_stuck = -1;

 private:
  void add(const RrtNode& n);

  const CollisionChecker& checker_;
  std::uint64_t& queries_;
  std::vector<RrtNode> nodes_;
  NodeIndex index_;
};

}  // namespace torrt::detail
