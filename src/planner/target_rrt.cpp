// The target-oriented RRT, Algorithms 1-2 of the paper (see docs/planner.md).
#include "torrt/planner/target_rrt.hpp"

#include "torrt/core/error.hpp"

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
                  which.c_str(), p.x(), p.y(), p.z(), pc.clearance_m, checker.safeDistance());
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

  struct Node {
    Vec3 p;
    int parent;
    double clearance;
  };
  std::vector<Node> tree;
  tree.push_back({start, -1, cc.clearance(start)});
  ++res.collision_queries;
  auto extractPath = [&](int last) {
    Path rev;
    for (int i = last; i >= 0; i = tree[static_cast<std::size_t>(i)].parent) rev.push_back(tree[static_cast<std::size_t>(i)].p);
    res.path.assign(rev.rbegin(), rev.rend());
    res.path.push_back(goal);
    res.tree_size = tree.size();
  };
  auto tryConnect = [&](int from) {  // the exact final connection to the target
    const Node& n = tree[static_cast<std::size_t>(from)];
    const SegmentCheck sc = cc.checkSegment(n.p, n.clearance, goal);
    res.collision_queries += sc.queries;
    return sc.free;
  };
  // Algorithm 2, line 1: if the way to the target is free, take it.
  if (tryConnect(0)) {
    extractPath(0);
    return finish(PlanStatus::Solved);
  }

  Rng rng(options_.seed);
  const Aabb& box = cc.cspace();
  const double step = options_.step_size_m;
  const double deadline = options_.max_time_s;
  for (std::size_t it = 0; it < options_.max_iterations; ++it) {
    res.iterations = it + 1;
    if ((it & 31) == 0) {
      if (std::chrono::duration<double>(Clock::now() - t0).count() > deadline) {
        res.tree_size = tree.size();
        res.message = "no path within the time budget of " + std::to_string(deadline) + " s";
        return finish(PlanStatus::Timeout);
      }
      if (stop && stop()) {
        res.tree_size = tree.size();
        res.message = "stopped by the caller";
        return finish(PlanStatus::Stopped);
      }
    }
    // Target orientation: with probability p_g the sample is the target itself.
    const bool to_target = rng.uniform() < options_.goal_bias;
    Vec3 x = goal;
    if (!to_target)
      x = Vec3(rng.uniform(box.min_m.x(), box.max_m.x()), rng.uniform(box.min_m.y(), box.max_m.y()),
               rng.uniform(box.min_m.z(), box.max_m.z()));
    // NEARESTNODE
    int nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tree.size(); ++i) {
      const double d2 = (tree[i].p - x).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = static_cast<int>(i);
      }
    }
    if (to_target && options_.direct_connect && tryConnect(nearest)) {
      extractPath(nearest);
      return finish(PlanStatus::Solved);
    }
    // STEER: one StepSize toward the sample; toward the target, keep stepping while the way is
    // free (the target-oriented greedy extension), so that open stretches cost one iteration.
    int from = nearest;
    const int max_steps = to_target ? options_.greedy_steps : 1;
    for (int k = 0; k < max_steps; ++k) {
      const Node nn = tree[static_cast<std::size_t>(from)];
      const Vec3 dir = x - nn.p;
      const double dist = dir.norm();
      if (dist < 1e-9) break;
      const Vec3 x_new = dist > step ? Vec3(nn.p + dir * (step / dist)) : x;
      const SegmentCheck sc = cc.checkSegment(nn.p, nn.clearance, x_new);
      res.collision_queries += sc.queries;
      if (!sc.free) break;
      tree.push_back({x_new, from, sc.end_clearance_m});
      from = static_cast<int>(tree.size()) - 1;
      // FLAG: within one StepSize of the target, then the exact final connection.
      if ((x_new - goal).norm() < step && tryConnect(from)) {
        extractPath(from);
        return finish(PlanStatus::Solved);
      }
      if (dist <= step) break;
    }
  }
  res.tree_size = tree.size();
  res.message = "no path within " + std::to_string(options_.max_iterations) + " iterations";
  return finish(PlanStatus::IterationLimit);
}

}  // namespace torrt
