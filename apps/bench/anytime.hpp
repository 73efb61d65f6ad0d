#pragma once
// The anytime comparison: the best certified length found by a time t, for t up to a budget per
// query: torrt (seeded restarts + shortcut) against OMPL's asymptotically optimal planners.
#include "bench/planner_runs.hpp"

namespace torrt::bench {

struct AnytimeCurve {
  std::string set, planner;
  std::size_t query = 0;
  double reference_m = 0;
  std::vector<std::pair<double, double>> points;  // (time [s], best certified length so far [m])
};

/// The curves of every query of `qs`, `budget_s` each: torrt anytime, then (with OMPL) RRT*,
/// Informed RRT* and BIT* through the certified adaptor. Query qi uses seed + qi.
std::vector<AnytimeCurve> anytimeCurves(const BenchContext& ctx, const QuerySet& qs, const OmplSetups& setups,
                                        double budget_s, std::uint64_t seed, bool progress);

/// Adds anytime.md and anytime.csv to `outputs`; returns the table (for summary.md).
std::string addAnytimeOutputs(const std::vector<AnytimeCurve>& curves, double budget_s, OutputSet& outputs);

}  // namespace torrt::bench
