#include "bench/anytime.hpp"

#include "common/outputs.hpp"

#include "torrt/smoothing/smoother.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace torrt::bench {
namespace {

/// torrt anytime: repeated seeded solves (bidirectional) + shortcut, keeping the best, until the
/// budget is spent.
AnytimeCurve torrtAnytime(const BenchContext& ctx, const CheckerPtr& cc, const Query& q, double budget_s,
                          std::uint64_t seed) {
  AnytimeCurve c;
  c.planner = "torrt anytime (restarts + shortcut)";
  const auto t0 = Clock::now();
  double best = std::numeric_limits<double>::infinity();
  for (std::uint64_t k = 0;; ++k) {
    const double left = budget_s - since(t0);
    if (left <= 0) break;
    RrtOptions ro;
    ro.step_size_m = ctx.step_size_m;
    ro.bidirectional = true;
    ro.seed = seed * 1000003ULL + k;
    ro.max_time_s = left;
    TargetRrt rrt(cc, ro);
    const PlanResult r = rrt.solve(q.start, q.goal);
    if (!r.solved()) continue;
    SmoothingOptions so;
    so.kind = SmootherKind::Shortcut;
    so.shortcut.seed = ro.seed;
    const SmoothingResult sr = smoothPath(r.path, *cc, so);
    const double len = sr.ok() ? sr.length_after_m : r.length_m;
    if (since(t0) > budget_s) break;
    if (len < best) {
      best = len;
      c.points.emplace_back(since(t0), best);
    }
  }
  return c;
}

std::string anytimeTable(const std::vector<AnytimeCurve>& curves, const std::vector<double>& checkpoints) {
  std::map<std::pair<std::string, std::string>, std::vector<const AnytimeCurve*>> by;
  for (const auto& c : curves) by[{c.set, c.planner}].push_back(&c);
  std::string o = "| set | planner |";
  for (double t : checkpoints) o += " t = " + fmt(t) + " s |";
  o += "\n|---|---|";
  for (std::size_t i = 0; i < checkpoints.size(); ++i) o += "---|";
  o += "\n";
  for (const auto& [key, v] : by) {
    o += "| " + key.first + " | " + key.second + " |";
    for (double t : checkpoints) {
      std::vector<double> ratios;
      std::size_t have = 0;
      for (const auto* c : v) {
        double best = kNaN;
        for (const auto& [ts, len] : c->points)
          if (ts <= t) best = std::isfinite(best) ? std::min(best, len) : len;
        if (std::isfinite(best)) {
          ++have;
          ratios.push_back(best / c->reference_m);
        }
      }
      o += " " + fmt(interpolatedQuantile(ratios, 0.5), 4) + " (" + std::to_string(have) + "/" +
           std::to_string(v.size()) + ") |";
    }
    o += "\n";
  }
  return o;
}

}  // namespace

std::vector<AnytimeCurve> anytimeCurves(const BenchContext& ctx, const QuerySet& qs, const OmplSetups& setups,
                                        double budget_s, std::uint64_t seed, bool progress) {
  std::vector<AnytimeCurve> curves;
  Progress bar(qs.queries.size(), progress);
  for (std::size_t qi = 0; qi < qs.queries.size(); ++qi) {
    const Query& q = qs.queries[qi];
    AnytimeCurve c = torrtAnytime(ctx, qs.planning, q, budget_s, seed + qi);
    c.set = qs.name;
    c.query = qi;
    c.reference_m = q.reference_length_m;
    curves.push_back(c);
#if TORRT_HAVE_OMPL
    for (const char* fam : {"RRTstar", "InformedRRTstar", "BITstar"}) {
      PlannerSpec spec{std::string(fam) + "/ours", fam, 0, false, true};
      AnytimeCurve oc;
      runOmpl(ctx, qs.checker, setups, spec, q, seed + qi, budget_s, &oc.points);
      oc.set = qs.name;
      oc.planner = spec.id + " (anytime)";
      oc.query = qi;
      oc.reference_m = q.reference_length_m;
      curves.push_back(oc);
    }
#else
    (void)setups;
#endif
    bar.step(qs.name + " anytime");
  }
  return curves;
}

std::string addAnytimeOutputs(const std::vector<AnytimeCurve>& curves, double budget_s, OutputSet& outputs) {
  std::vector<double> cps;
  for (double t : {0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0})
    if (t < budget_s * 0.99) cps.push_back(t);
  cps.push_back(budget_s);
  const std::string table = anytimeTable(curves, cps);
  outputs.add(cli::out::kAnytimeMd, table);
  std::string csv = "set,planner,query,time_s,best_length_m,reference_m\n";
  for (const auto& c : curves)
    for (const auto& [t, l] : c.points)
      csv += c.set + "," + c.planner + "," + std::to_string(c.query) + "," + fmt(t, 6) + "," + fmt(l, 7) + "," +
             fmt(c.reference_m, 7) + "\n";
  outputs.add(cli::out::kAnytimeCsv, csv);
  return table;
}

}  // namespace torrt::bench
