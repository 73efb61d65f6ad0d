#pragma once
// One run of one planner on one query, for the planner and the anytime comparisons: torrt's
// target-oriented RRT, and OMPL's planners through the certified adaptor ("ours") or the way
// OMPL users check states ("users").
#include "bench/bench_common.hpp"

#if TORRT_HAVE_OMPL
#include "torrt/ompl/adaptor.hpp"
#endif

#include <utility>

namespace torrt::bench {

struct PlannerSpec {
  std::string id;      // e.g. "torrt p_g=0.1", "RRTConnect/users"
  std::string family;  // torrt, RRT, RRTConnect, RRTstar, InformedRRTstar, BITstar
  double goal_bias = 0.1;
  bool bidirectional = false;
  bool ours = true;                                // OMPL: certified adaptor (true) or "as users do" (false)
  RrtAlgorithm algorithm = RrtAlgorithm::OneTree;  // torrt: the variant (bidirectional sets Bidirectional)
};

/// The planners a --planners list names; UsageError for an unknown name or an empty list.
std::vector<PlannerSpec> selectPlanners(const std::string& list);

/// One query set: the same queries, C-space and S for every planner.
struct QuerySet {
  std::string name;
  CheckerPtr checker;   // kd-tree: query generation, re-verification, smoothing
  CheckerPtr planning;  // what torrt and the certified OMPL adaptor plan with (--planning-checker)
  std::vector<Query> queries;
  double generation_s = 0;
};

/// `cc` plans; `verify` (torrt's kd-tree checker) re-verifies and smooths.
Run runTorrt(const BenchContext& ctx, const CheckerPtr& cc, const CheckerPtr& verify, const PlannerSpec& spec,
             const Query& q, std::uint64_t seed);

#if TORRT_HAVE_OMPL
struct OmplSetups {
  omplx::OmplSetup ours, users;
};
#else
struct OmplSetups {};  // this build has no OMPL
#endif

#if TORRT_HAVE_OMPL

/// One OMPL solve to the first exact solution (or the budget). `anytime_s` > 0: run the whole
/// budget instead and record the best length over time in `curve` (time [s], length [m]).
Run runOmpl(const BenchContext& ctx, const CheckerPtr& cc, const OmplSetups& setups, const PlannerSpec& spec,
            const Query& q, std::uint64_t seed, double anytime_s = 0,
            std::vector<std::pair<double, double>>* curve = nullptr);
#endif

}  // namespace torrt::bench
