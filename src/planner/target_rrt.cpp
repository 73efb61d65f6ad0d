// The target-oriented RRT, Algorithms 1-2 of the paper (see docs/planner.md).
#include "torrt/planner/target_rrt.hpp"

#include "torrt/core/error.hpp"
#include "planner/node_index.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace torrt {

std::string toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::IterationLimit: return "iteration_limit";
    case PlanStatus::Stopped: return "stopped";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
  }
  return "unknown";
}

std::string describeEndpointProblem(const CollisionChecker& checker, const Vec3& p, const std::string& which) {
  char buf[512];
  if (!p.allFinite()) return which + " has non-finite coordinates";
  const Aabb& cs = checker.cspace();
  if (!cs.contains(p)) {
    std::snprintf(buf, sizeof buf, "%s (%.3f, %.3f, %.3f) is outside the C-space [%.3f, %.3f] x [%.3f, %.3f] x [%.3f, %.3f]",
                  which.c_str(), p.x(), p.y(), p.z(), cs.min_m.x(), cs.max_m.x(), cs.min_m.y(), cs.max_m.y(),
                  cs.min_m.z(), cs.max_m.z());
    return buf;
  }
  const PointCheck pc = checker.checkPoint(p);
  if (pc.free()) return "";
  if (pc.status == PointStatus::BelowSurface) {
    std::snprintf(buf, sizeof buf,
                  "%s (%.3f, %.3f, %.3f) is under the sampled surface (airborne map: inside a structure or below ground)",
                  which.c_str(), p.x(), p.y(), p.z());
  } else {
    std::snprintf(buf, sizeof buf, "%s (%.3f, %.3f, %.3f) is in collision: clearance %.3f m < safe distance %.3f m",
                  which.c_str(), p.x(), p.y(), p.z(), checker.clearanceExact(p), checker.safeDistance());
  }
  return buf;
}

void RrtOptions::validate() const {
  auto bad = [](const std::string& f, double v, const std::string& why) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    throw InvalidArgument(f + ": " + buf + " " + why);
  };
  if (!std::isfinite(step_size_m) || !(step_size_m > 0.0)) bad("step_size_m", step_size_m, "must be > 0");
  if (!std::isfinite(goal_bias) || goal_bias < 0.0 || goal_bias > 1.0) bad("goal_bias", goal_bias, "must be in [0, 1]");
  if (!std::isfinite(max_time_s) || !(max_time_s > 0.0)) bad("max_time_s", max_time_s, "must be > 0");
  if (max_iterations == 0) bad("max_iterations", 0, "must be > 0");
  if (greedy_steps < 1) bad("greedy_steps", greedy_steps, "must be >= 1");
  if (random_steps < 0) bad("random_steps", random_steps, "must be >= 0 (0 = auto)");
  if (free_space_tries < 0 || free_space_tries > 1000) bad("free_space_tries", free_space_tries, "must be in [0, 1000]");
}

TargetRrt::TargetRrt(CheckerPtr checker, RrtOptions options) : checker_(std::move(checker)), options_(options) {
  if (!checker_) throw InvalidArgument("checker: null");
  options_.validate();
}

PlanResult TargetRrt::solve(const Vec3& start, const Vec3& goal, const StopCondition& stop) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PlanResult res;
  res.seed = options_.seed;
  const CollisionChecker& cc = *checker_;
  auto finish = [&](PlanStatus s) {
    res.status = s;
    res.planning_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    res.length_m = pathLength(res.path);
    return res;
  };
  res.message = describeEndpointProblem(cc, start, "start");
  if (!res.message.empty()) return finish(PlanStatus::InvalidStart);
  res.message = describeEndpointProblem(cc, goal, "goal");
  if (!res.message.empty()) return finish(PlanStatus::InvalidGoal);
  res.collision_queries += 2;

  // Trees of certified nodes; each stores its clearance so an edge check saves a query.
  struct Node {
    Vec3 p;
    int parent;
    double clearance;
  };
  struct Tree {
    std::vector<Node> nodes;
    detail::NodeIndex index;  // NEARESTNODE
    // Toward the other tree's root (fixed) from a given node every check repeats exactly, so a
    // node from which the direct connection failed, or whose first greedy step was blocked, is
    // not tried again: the same answers, without their queries.
    int direct_failed = -1, greedy_stuck = -1;
    void add(const Node& n) {
      nodes.push_back(n);
      index.add(n.p);
    }
    int nearest(const Vec3& x) const { return index.nearest(x); }
    Path branch(int i) const {  // root ... node i
      Path rev;
      for (; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) rev.push_back(nodes[static_cast<std::size_t>(i)].p);
      return Path(rev.rbegin(), rev.rend());
    }
  };
  Tree from_start, from_goal;
  from_start.add({start, -1, cc.clearance(start)});
  from_goal.add({goal, -1, cc.clearance(goal)});
  res.collision_queries += 2;
  const double step = options_.step_size_m;
  const int random_steps = options_.randomSteps(cc.mapKind());
  auto treeSize = [&] { return from_start.nodes.size() + (options_.bidirectional ? from_goal.nodes.size() : 0); };
  // The exact final connection between node i of `t` and p, a node (the target, or the other
  // tree's newest) whose clearance is known.
  auto connects = [&](const Tree& t, int i, const Node& p) {
    const Node& n = t.nodes[static_cast<std::size_t>(i)];
    const SegmentCheck sc = cc.checkSegment(n.p, n.clearance, p.p, p.clearance);
    res.collision_queries += sc.queries;
    return sc.free;
  };
  // STEER from node i of t toward x, one StepSize at a time, up to max_steps; returns the last
  // node added (or -1). `reached` is set when x itself was added. x_clearance: x's clearance if
  // x is a node (the target, the other tree's newest), else negative.
  auto extend = [&](Tree& t, int i, const Vec3& x, double x_clearance, int max_steps, bool& reached) {
    int last = -1;
    reached = false;
    for (int k = 0; k < max_steps; ++k) {
      const Node nn = t.nodes[static_cast<std::size_t>(i)];
      const Vec3 dir = x - nn.p;
      const double dist = dir.norm();
      if (dist < 1e-9) {
        reached = true;
        break;
      }
      const Vec3 x_new = dist > step ? Vec3(nn.p + dir * (step / dist)) : x;
      const SegmentCheck sc = cc.checkSegment(nn.p, nn.clearance, x_new, dist > step ? -1.0 : x_clearance);
      res.collision_queries += sc.queries;
      if (!sc.free) break;
      t.add({x_new, i, sc.end_clearance_m});
      i = last = static_cast<int>(t.nodes.size()) - 1;
      if (dist <= step) {
        reached = true;
        break;
      }
    }
    return last;
  };
  auto solvedWith = [&](Path p) {
    res.path = std::move(p);
    res.tree_size = treeSize();
    return finish(PlanStatus::Solved);
  };

  // Algorithm 2, line 1: if the way to the target is free, take it.
  const Node goal_node = from_goal.nodes.front();
  if (connects(from_start, 0, goal_node)) return solvedWith({start, goal});

  Rng rng(options_.seed);
  const Aabb& box = cc.cspace();
  const double deadline = options_.max_time_s;
  Tree* a = &from_start;  // the tree grown this iteration
  Tree* b = &from_goal;   // the other one (bidirectional only)
  for (std::size_t it = 0; it < options_.max_iterations; ++it) {
    res.iterations = it + 1;
    if ((it & 31) == 0) {
      if (std::chrono::duration<double>(Clock::now() - t0).count() > deadline) {
        res.tree_size = treeSize();
        res.message = "no path within the time budget of " + std::to_string(deadline) + " s";
        return finish(PlanStatus::Timeout);
      }
      if (stop && stop()) {
        res.tree_size = treeSize();
        res.message = "stopped by the caller";
        return finish(PlanStatus::Stopped);
      }
    }
    // Target orientation: with probability p_g the sample is the target itself (the other
    // tree's root when growing two trees).
    const bool to_target = rng.uniform() < options_.goal_bias;
    const Node target = b->nodes.front();
    Vec3 x = target.p;
    if (!to_target) {
      // Uniform in the C-space box; with free_space_tries > 0, redrawn while the checker's
      // cheap lookup says the sample is surely closer than S to the map (up to that many times;
      // the last draw is kept either way).
      for (int tries = 0;; ++tries) {
        x = uniformIn(rng, box);
        if (tries >= options_.free_space_tries || !cc.surelyBlocked(x)) break;
      }
    }
    const int nearest = a->nearest(x);
    if (!options_.bidirectional) {
      if (to_target && options_.direct_connect && nearest != a->direct_failed) {
        if (connects(*a, nearest, goal_node)) {
          Path p = a->branch(nearest);
          p.push_back(goal);
          return solvedWith(std::move(p));
        }
        a->direct_failed = nearest;
      }
      if (to_target && nearest == a->greedy_stuck) continue;
      // STEER one StepSize toward the sample (random_steps, 1 by default here); toward the target
      // keep stepping while the way is free (the target-oriented greedy extension).
      bool reached = false;
      const int last = extend(*a, nearest, x, to_target ? target.clearance : -1.0,
                            to_target ? options_.greedy_steps : random_steps, reached);
      if (to_target && last < 0) a->greedy_stuck = nearest;
      // FLAG: within one StepSize of the target, then the exact final connection.
      if (last >= 0 && (a->nodes[static_cast<std::size_t>(last)].p - goal).norm() < step && connects(*a, last, goal_node)) {
        Path p = a->branch(last);
        p.push_back(goal);
        return solvedWith(std::move(p));
      }
      continue;
    }
    // Bidirectional: extend one tree (greedily by default: random_steps), then pull the other
    // greedily toward its newest node.
    if (to_target && nearest == a->greedy_stuck) {
      std::swap(a, b);
      continue;
    }
    bool reached = false;
    const int last = extend(*a, nearest, x, to_target ? target.clearance : -1.0,
                            to_target ? options_.greedy_steps : random_steps, reached);
    if (to_target && last < 0) a->greedy_stuck = nearest;
    if (last >= 0) {
      const Vec3 x_new = a->nodes[static_cast<std::size_t>(last)].p;
      const int nb = b->nearest(x_new);
      const int last_b = extend(*b, nb, x_new, a->nodes[static_cast<std::size_t>(last)].clearance, options_.greedy_steps, reached);
      const int tip = last_b >= 0 ? last_b : nb;
      if (reached || ((b->nodes[static_cast<std::size_t>(tip)].p - x_new).norm() < step && connects(*b, tip, a->nodes[static_cast<std::size_t>(last)]))) {
        // When reached, the tip *is* x_new (already certified): drop the duplicate.
        Path pa = a->branch(last), pb = b->branch(tip);
        if (reached) pb.pop_back();
        Path p = a == &from_start ? pa : pb;
        Path q = a == &from_start ? pb : pa;
        p.insert(p.end(), q.rbegin(), q.rend());
        return solvedWith(std::move(p));
      }
    }
    std::swap(a, b);
  }
  res.tree_size = treeSize();
  res.message = "no path within " + std::to_string(options_.max_iterations) + " iterations";
  return finish(PlanStatus::IterationLimit);
}

}  // namespace torrt
