// The target-oriented RRT, Algorithms 1-2 of the paper (see docs/planner.md).
#include "torrt/planner/target_rrt.hpp"

#include "torrt/core/error.hpp"
#include "planner/rrt_tree.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

namespace torrt {

std::string toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::Timeout:
      return "timeout";
    case PlanStatus::IterationLimit:
      return "iteration_limit";
    case PlanStatus::Stopped:
      return "stopped";
    case PlanStatus::InvalidStart:
      return "invalid_start";
    case PlanStatus::InvalidGoal:
      return "invalid_goal";
  }
  return "unknown";
}

std::string describeEndpointProblem(const CollisionChecker& checker, const Vec3& p, const std::string& which,
                                    const Vec3& shown_offset) {
  char buf[512];
  if (!p.allFinite()) return which + " has non-finite coordinates";
  const Aabb& cs = checker.cspace();
  // What the message prints: the user's frame.
  const Vec3 q = p + shown_offset;
  const Aabb box(cs.min_m + shown_offset, cs.max_m + shown_offset);
  if (!cs.contains(p)) {
    std::snprintf(buf, sizeof buf,
                  "%s (%.3f, %.3f, %.3f) is outside the C-space [%.3f, %.3f] x [%.3f, %.3f] x [%.3f, %.3f]",
                  which.c_str(), q.x(), q.y(), q.z(), box.min_m.x(), box.max_m.x(), box.min_m.y(), box.max_m.y(),
                  box.min_m.z(), box.max_m.z());
    return buf;
  }
  const PointCheck pc = checker.checkPoint(p);
  if (pc.free()) {
    // On the boundary of the free space no certified segment can leave p (each step certifies
    // only clearance - S): refused with the boundary named, not planned into an iteration limit.
    const double need = checker.safeDistance() + checker.minAdvance();
    if (pc.clearance_m >= need) return "";
    const double above_floor = p.z() - cs.min_m.z();
    if (above_floor < checker.minAdvance()) {
      std::snprintf(buf, sizeof buf,
                    "%s (%.3f, %.3f, %.3f) is on the C-space floor z = %.3f m (%.4f m above it; clearance %.4f m): "
                    "start and goal need clearance >= S + %.3f m = %.3f m to be certified; raise it by at least %.3f m",
                    which.c_str(), q.x(), q.y(), q.z(), box.min_m.z(), above_floor, pc.clearance_m,
                    checker.minAdvance(), need, std::ceil((need - pc.clearance_m) * 1e3) / 1e3);
    } else {
      std::snprintf(
          buf, sizeof buf,
          "%s (%.3f, %.3f, %.3f) is on the boundary of the free space: clearance %.4f m is less than S + %.3f m "
          "= %.3f m, the least a certified start or goal needs; move it at least %.3f m away from the map",
          which.c_str(), q.x(), q.y(), q.z(), pc.clearance_m, checker.minAdvance(), need,
          std::ceil((need - pc.clearance_m) * 1e3) / 1e3);
    }
    return buf;
  }
  if (pc.status == PointStatus::BelowSurface) {
    std::snprintf(
        buf, sizeof buf,
        "%s (%.3f, %.3f, %.3f) is under the sampled surface (airborne map: inside a structure or below ground)",
        which.c_str(), q.x(), q.y(), q.z());
  } else {
    std::snprintf(buf, sizeof buf, "%s (%.3f, %.3f, %.3f) is in collision: clearance %.3f m < safe distance %.3f m",
                  which.c_str(), q.x(), q.y(), q.z(), checker.clearanceExact(p), checker.safeDistance());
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
  if (!std::isfinite(max_time_s) || !(max_time_s > 0.0))
    bad("max_time_s", max_time_s, "must be a finite number > 0 [s]");
  if (max_iterations == 0) bad("max_iterations", 0, "must be > 0");
  if (greedy_steps < 1) bad("greedy_steps", greedy_steps, "must be >= 1");
  if (random_steps < 0) bad("random_steps", random_steps, "must be >= 0 (0 = auto)");
  if (free_space_tries < 0 || free_space_tries > 1000)
    bad("free_space_tries", free_space_tries, "must be in [0, 1000]");
}

std::string toString(RrtAlgorithm a) {
  switch (a) {
    case RrtAlgorithm::Auto:
      return "auto";
    case RrtAlgorithm::OneTree:
      return "one-tree";
    case RrtAlgorithm::Bidirectional:
      return "bidirectional";
    case RrtAlgorithm::Paper:
      return "paper";
  }
  return "unknown";
}

RrtAlgorithm parseRrtAlgorithm(const std::string& s, const std::string& what) {
  for (RrtAlgorithm a : {RrtAlgorithm::Auto, RrtAlgorithm::OneTree, RrtAlgorithm::Bidirectional, RrtAlgorithm::Paper})
    if (s == toString(a)) return a;
  throw InvalidArgument(what + ": '" + s + "' is not auto, one-tree, bidirectional or paper");
}

RrtOptions withAlgorithm(RrtOptions o, RrtAlgorithm a) {
  o.bidirectional = a == RrtAlgorithm::Bidirectional;
  o.goal_tree_after = a == RrtAlgorithm::Auto ? kAutoGoalTreeAfter : 0;
  if (a == RrtAlgorithm::Paper) {
    o.free_space_tries = 0;
    o.greedy_steps = 1;
    o.random_steps = 1;
  }
  return o;
}

std::string algorithmNote(RrtAlgorithm a, const RrtOptions& o, const PlanResult& r) {
  switch (a) {
    case RrtAlgorithm::Paper:
      return "Algorithms 1-2 as stated: one tree, uniform samples, one StepSize per extension";
    case RrtAlgorithm::OneTree:
      return "one target-oriented tree (asked for)";
    case RrtAlgorithm::Bidirectional:
      return "start and goal trees from the first iteration (asked for)";
    case RrtAlgorithm::Auto:
      break;
  }
  if (r.goal_tree_from_iteration > 0)
    return "one target-oriented tree found no path in " + std::to_string(o.goal_tree_after) +
           " iterations: the goal tree grew too from iteration " + std::to_string(r.goal_tree_from_iteration);
  return "one target-oriented tree (the goal tree joins after " + std::to_string(o.goal_tree_after) +
         " iterations without a path; not needed)";
}

TargetRrt::TargetRrt(CheckerPtr checker, RrtOptions options) : checker_(std::move(checker)), options_(options) {
  if (!checker_) throw InvalidArgument("checker: null");
  options_.validate();
}

namespace {

using Clock = std::chrono::steady_clock;
using detail::ExtendStatus;
using detail::Extension;
using detail::RrtNode;
using detail::RrtTree;

/// One solve(): the trees, the RNG, the budget and the result being filled in.
class Search {
 public:
  Search(const CollisionChecker& checker, const RrtOptions& options, const StopCondition& stop)
      : cc_(checker),
        opt_(options),
        stop_(stop),
        rng_(options.seed),
        random_steps_(options.randomSteps(checker.mapKind())) {
    res_.seed = options.seed;
    two_trees_ = options.bidirectional;
  }

  /// Algorithm 2: the direct way to the target if it is free, then grow the tree(s) until they
  /// reach the target (or each other) or a budget runs out.
  PlanResult run(const Vec3& start, const Vec3& goal) {
    res_.message = describeEndpointProblem(cc_, start, "start");
    if (!res_.message.empty()) return finish(PlanStatus::InvalidStart);
    res_.message = describeEndpointProblem(cc_, goal, "goal");
    if (!res_.message.empty()) return finish(PlanStatus::InvalidGoal);
    res_.collision_queries += 2;
    from_start_.emplace(cc_, start, res_.collision_queries);
    from_goal_.emplace(cc_, goal, res_.collision_queries);
    if (from_start_->connects(0, from_goal_->root())) return solvedWith({start, goal});
    a_ = &*from_start_;
    b_ = &*from_goal_;
    if (two_trees_) res_.goal_tree_from_iteration = 1;
    for (std::size_t it = 0; it < opt_.max_iterations; ++it) {
      res_.iterations = it + 1;
      if ((it & 31) == 0 && outOfBudget()) return finish(res_.status);
      if (!two_trees_ && opt_.goal_tree_after > 0 && it == opt_.goal_tree_after) bringInGoalTree(it + 1);
      std::optional<Path> path = two_trees_ ? growTwoTrees() : growOneTree();
      if (path) return solvedWith(std::move(*path));
    }
    res_.tree_size = treeSize();
    res_.message = "no path within " + std::to_string(opt_.max_iterations) + " iterations";
    return finish(PlanStatus::IterationLimit);
  }

 private:
  /// Algorithm 1 on the start tree: EXTEND toward the sample, then FLAG (within one StepSize of
  /// the target) and the exact final connection.
  std::optional<Path> growOneTree() {
    RrtTree& t = *a_;
    const RrtNode& goal = b_->root();
    const bool to_target = drawTargetSample();
    const Vec3 x = to_target ? goal.p : freeSample();
    const int nearest = t.nearest(x);
    if (to_target && opt_.direct_connect && nearest != t.direct_failed) {
      if (t.connects(nearest, goal)) return withGoal(t.branch(nearest));
      t.direct_failed = nearest;
    }
    if (to_target && nearest == t.greedy_stuck) return std::nullopt;
    const Extension e = extendToward(t, nearest, x, to_target, goal);
    if (e.last >= 0 && (t.node(e.last).p - goal.p).norm() < opt_.step_size_m && t.connects(e.last, goal)) {
      return withGoal(t.branch(e.last));
    }
    return std::nullopt;
  }

  /// RRT-Connect style: EXTEND tree a toward the sample (its target: the other tree's root), pull
  /// tree b greedily toward a's newest node, then swap the trees' roles.
  std::optional<Path> growTwoTrees() {
    const RrtNode target = b_->root();
    const bool to_target = drawTargetSample();
    const Vec3 x = to_target ? target.p : freeSample();
    const int nearest = a_->nearest(x);
    std::optional<Path> path;
    if (!(to_target && nearest == a_->greedy_stuck)) {
      const Extension e = extendToward(*a_, nearest, x, to_target, target);
      if (e.last >= 0) path = connectTrees(e.last);
    }
    std::swap(a_, b_);
    return path;
  }

  /// The automatic mode's switch: from iteration `from` on, both trees grow (the start tree is
  /// kept), with the two-tree extension toward random samples.
  void bringInGoalTree(std::size_t from) {
    two_trees_ = true;
    res_.goal_tree_from_iteration = from;
    random_steps_ = opt_.randomSteps(cc_.mapKind(), true);
    a_ = &*from_start_;
    b_ = &*from_goal_;
  }

  /// Tree b toward node `last` of tree a; the joined path (start first) if they meet.
  std::optional<Path> connectTrees(int last) {
    const RrtNode x_new = a_->node(last);
    const int nb = b_->nearest(x_new.p);
    const Extension e = b_->extend(nb, x_new.p, x_new.clearance, opt_.greedy_steps, opt_.step_size_m);
    const int tip = e.last >= 0 ? e.last : nb;
    const bool reached = e.status == ExtendStatus::Reached;
    if (!reached && !((b_->node(tip).p - x_new.p).norm() < opt_.step_size_m && b_->connects(tip, x_new))) {
      return std::nullopt;
    }
    // When reached, the tip *is* x_new (already certified): drop the duplicate.
    Path pa = a_->branch(last), pb = b_->branch(tip);
    if (reached) pb.pop_back();
    const bool a_is_start = a_ == &*from_start_;
    Path p = a_is_start ? std::move(pa) : std::move(pb);
    const Path q = a_is_start ? std::move(pb) : std::move(pa);
    p.insert(p.end(), q.rbegin(), q.rend());
    return p;
  }

  /// STEER toward x: one StepSize toward a random sample (random_steps), and toward the target
  /// while the way is free (the target-oriented greedy extension, greedy_steps).
  Extension extendToward(RrtTree& t, int nearest, const Vec3& x, bool to_target, const RrtNode& target) {
    const Extension e = t.extend(nearest, x, to_target ? target.clearance : -1.0,
                                 to_target ? opt_.greedy_steps : random_steps_, opt_.step_size_m);
    if (to_target && e.last < 0) t.greedy_stuck = nearest;
    return e;
  }

  /// Target orientation: with probability p_g the sample is the target itself (the other
  /// tree's root when growing two trees).
  bool drawTargetSample() { return rng_.uniform() < opt_.goal_bias; }

  /// Uniform in the C-space box; with free_space_tries > 0, redrawn while the checker's cheap
  /// lookup says the sample is surely closer than S to the map (up to that many times; the last
  /// draw is kept either way).
  Vec3 freeSample() {
    for (int tries = 0;; ++tries) {
      const Vec3 x = uniformIn(rng_, cc_.cspace());
      if (tries >= opt_.free_space_tries || !cc_.surelyBlocked(x)) return x;
    }
  }

  /// True (with status and message set) once the time budget or the stop condition ends the search.
  bool outOfBudget() {
    if (elapsed() > opt_.max_time_s) {
      res_.status = PlanStatus::Timeout;
      res_.message = "no path within the time budget of " + std::to_string(opt_.max_time_s) + " s";
    } else if (stop_ && stop_()) {
      res_.status = PlanStatus::Stopped;
      res_.message = "stopped by the caller";
    } else {
      return false;
    }
    res_.tree_size = treeSize();
    return true;
  }

  Path withGoal(Path p) const {
    p.push_back(from_goal_->root().p);
    return p;
  }
  std::size_t treeSize() const { return from_start_->size() + (two_trees_ ? from_goal_->size() : 0); }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  PlanResult solvedWith(Path p) {
    res_.path = std::move(p);
    res_.tree_size = treeSize();
    return finish(PlanStatus::Solved);
  }
  PlanResult finish(PlanStatus s) {
    res_.status = s;
    res_.planning_time_s = elapsed();
    res_.length_m = pathLength(res_.path);
    return res_;
  }

  const CollisionChecker& cc_;
  const RrtOptions& opt_;
  const StopCondition& stop_;
  const Clock::time_point t0_ = Clock::now();
  PlanResult res_;
  Rng rng_;
  int random_steps_;
  bool two_trees_ = false;
  std::optional<RrtTree> from_start_, from_goal_;
  RrtTree* a_ = nullptr;  // the tree grown this iteration
  RrtTree* b_ = nullptr;  // the other one (its root is the target)
};

}  // namespace

PlanResult TargetRrt::solve(const Vec3& start, const Vec3& goal, const StopCondition& stop) {
  return Search(*checker_, options_, stop).run(start, goal);
}

}  // namespace torrt
