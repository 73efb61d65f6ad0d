#include "planner/rrt_tree.hpp"

namespace torrt::detail {

RrtTree::RrtTree(const CollisionChecker& checker, const Vec3& root, std::uint64_t& queries)
    : checker_(checker), queries_(queries) {
  add({root, -1, checker_.clearance(root)});
  ++queries_;
}

void RrtTree::add(const RrtNode& n) {
  nodes_.push_back(n);
  index_.add(n.p);
}

Path RrtTree::branch(int i) const {
  Path rev;
  for (; i >= 0; i = node(i).parent) rev.push_back(node(i).p);
  return Path(rev.rbegin(), rev.rend());
}

Extension RrtTree::extend(int i, const Vec3& x, double x_clearance, int max_steps, double step) {
  Extension e;
  for (int k = 0; k < max_steps; ++k) {
    const RrtNode from = node(i);
    const Vec3 dir = x - from.p;
    const double dist = dir.norm();
    if (dist < 1e-9) {
      e.status = ExtendStatus::Reached;
      return e;
    }
    const Vec3 x_new = dist > step ? Vec3(from.p + dir * (step / dist)) : x;
    const SegmentCheck sc = checker_.checkSegment(from.p, from.clearance, x_new, dist > step ? -1.0 : x_clearance);
    queries_ += sc.queries;
    if (!sc.free) break;
    add({x_new, i, sc.end_clearance_m});
    i = e.last = static_cast<int>(nodes_.size()) - 1;
    if (dist <= step) {
      e.status = ExtendStatus::Reached;
      return e;
    }
  }
  e.status = e.last >= 0 ? ExtendStatus::Advanced : ExtendStatus::Trapped;
  return e;
}

bool RrtTree::connects(int i, const RrtNode& p) const {
  const RrtNode& n = node(i);
  const SegmentCheck sc = checker_.checkSegment(n.p, n.clearance, p.p, p.clearance);
  queries_ += sc.queries;
  return sc.free;
}

}  // namespace torrt::detail
