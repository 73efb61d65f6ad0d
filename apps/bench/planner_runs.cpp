#include "bench/planner_runs.hpp"

#include "torrt/smoothing/smoother.hpp"

#if TORRT_HAVE_OMPL
#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>

namespace torrt::bench {
namespace {

std::vector<PlannerSpec> allPlanners() {
  std::vector<PlannerSpec> v;
  for (double pg : {0.0, 0.1, 0.5}) v.push_back({"torrt p_g=" + fmt(pg), "torrt", pg, false, true});
  v.push_back({"torrt bidir p_g=0.1", "torrt", 0.1, true, true, RrtAlgorithm::Bidirectional});
  v.push_back({"torrt auto p_g=0.1", "torrt", 0.1, false, true, RrtAlgorithm::Auto});
  v.push_back({"torrt paper p_g=0.1", "torrt", 0.1, false, true, RrtAlgorithm::Paper});
#if TORRT_HAVE_OMPL
  for (const char* f : {"RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar"})
    for (bool ours : {true, false}) v.push_back({std::string(f) + (ours ? "/ours" : "/users"), f, 0, false, ours});
#endif
  return v;
}

}  // namespace

std::vector<PlannerSpec> selectPlanners(const std::string& list) {
  const auto all = allPlanners();
  std::vector<PlannerSpec> out;
  for (const auto& tok : splitList(list)) {
    const std::string t = lower(tok);
    bool any = false;
    for (const auto& p : all) {
      const bool match = t == "all" || t == lower(p.id) || t == lower(p.family) ||
                         (t == "ompl" && p.family != "torrt") || (t == "ours" && p.family != "torrt" && p.ours) ||
                         (t == "users" && !p.ours);
      if (!match) continue;
      any = true;
      if (std::none_of(out.begin(), out.end(), [&](const PlannerSpec& q) { return q.id == p.id; })) out.push_back(p);
    }
    if (!any) {
#if TORRT_HAVE_OMPL
      throw cli::UsageError("--planners: '" + tok +
                            "' is not a planner (all, torrt, ompl, ours, users, RRT, RRTConnect, "
                            "RRTstar, InformedRRTstar, BITstar, or an id like RRTConnect/users)");
#else
      throw cli::UsageError("--planners: '" + tok + "' is not a planner (this build has no OMPL: only all, torrt)");
#endif
    }
  }
  if (out.empty()) throw cli::UsageError("--planners: empty list");
  return out;
}

Run runTorrt(const BenchContext& ctx, const CheckerPtr& cc, const CheckerPtr& verify, const PlannerSpec& spec,
             const Query& q, std::uint64_t seed) {
  Run run;
  run.planner = spec.id;
  run.seed = seed;
  RrtOptions ro;
  ro.step_size_m = ctx.step_size_m;
  ro.goal_bias = spec.goal_bias;
  ro = withAlgorithm(ro, spec.bidirectional ? RrtAlgorithm::Bidirectional : spec.algorithm);
  ro.seed = seed;
  ro.max_time_s = ctx.max_time_s;
  TargetRrt rrt(cc, ro);
  const auto t0 = Clock::now();
  const PlanResult r = rrt.solve(q.start, q.goal);
  run.time_s = since(t0);
  run.status = toString(r.status);
  run.queries = r.collision_queries;
  run.tree_size = r.tree_size;
  run.solved = r.solved();
  if (run.solved) finishPath(ctx, *verify, r.path, run);
  return run;
}

#if TORRT_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
ob::PlannerPtr makeOmplPlanner(const std::string& family, const ob::SpaceInformationPtr& si) {
  if (family == "RRT") return std::make_shared<og::RRT>(si);
  if (family == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (family == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (family == "InformedRRTstar") return std::make_shared<og::InformedRRTstar>(si);
  if (family == "BITstar") return std::make_shared<og::BITstar>(si);
  throw InvalidArgument("planner family: '" + family + "' unknown");
}
}  // namespace

Run runOmpl(const BenchContext& ctx, const CheckerPtr& cc, const OmplSetups& setups, const PlannerSpec& spec,
            const Query& q, std::uint64_t seed, double anytime_s, std::vector<std::pair<double, double>>* curve) {
  Run run;
  run.planner = spec.id;
  run.seed = seed;  // OMPL's RNG is process-global: seeded once in main() with --seed
  const omplx::OmplSetup& setup = spec.ours ? setups.ours : setups.users;
  const auto& si = setup.si;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si), g(si);
  omplx::fromVec3(q.start, s.get());
  omplx::fromVec3(q.goal, g.get());
  pdef->setStartAndGoalStates(s, g);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ob::PlannerPtr planner = makeOmplPlanner(spec.family, si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  setup.counts->reset();
  // The asymptotically optimal planners publish their solution to the problem definition only
  // when solve() returns, but report each improvement through the intermediate-solution
  // callback: the first report is the time to the first solution, and stops the solve.
  std::atomic<bool> first_found{false};
  double first_s = kNaN;
  const auto t0 = Clock::now();
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) {
        const double t = since(t0);
        if (!first_found.exchange(true)) first_s = t;
        if (curve) curve->emplace_back(t, cost.value());
      });
  const ob::PlannerTerminationCondition ptc =
      anytime_s > 0
          ? ob::timedPlannerTerminationCondition(anytime_s)
          : ob::plannerOrTerminationCondition(
                ob::timedPlannerTerminationCondition(ctx.max_time_s),
                ob::PlannerTerminationCondition([&] { return first_found.load() || pdef->hasExactSolution(); }));
  const ob::PlannerStatus st = planner->solve(ptc);
  run.time_s = since(t0);
  if (anytime_s <= 0 && std::isfinite(first_s)) run.time_s = std::min(run.time_s, first_s);
  run.status = st.asString();
  run.queries = setup.counts->distance_queries.load();
  ob::PlannerData pd(si);
  planner->getPlannerData(pd);
  run.tree_size = pd.numVertices();
  run.solved = st == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (!run.solved) return run;
  auto* sol = pdef->getSolutionPath()->as<og::PathGeometric>();
  const Path path = omplx::toPath(*sol);
  if (curve && (curve->empty() || std::abs(curve->back().second - pathLength(path)) > 1e-9))
    curve->emplace_back(run.time_s, pathLength(path));
  finishPath(ctx, *cc, path, run);
  // What an OMPL user does next: simplify with the same space information (same validity rule).
  og::PathGeometric simplified(*sol);
  og::PathSimplifier simplifier(si);
  simplifier.simplify(simplified, 1.0);
  const Path sp = omplx::toPath(simplified);
  run.simplified_m = pathLength(sp);
  run.simplified_certified = certifiedPath(*cc, sp);
  return run;
}
#endif

}  // namespace torrt::bench
