// The planner comparison: every selected planner on the same feasible queries of the open and the
// low-altitude set, each path re-certified by torrt's kd-tree checker; results.csv, summary.md,
// the time charts and (with --anytime) the anytime comparison.
#include "bench/anytime.hpp"
#include "bench/modes.hpp"

#include "common/outputs.hpp"

#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/collision/octomap_checker.hpp"
#include "torrt/io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace torrt::bench {
namespace {

struct Summary {
  std::string set, planner;
  std::size_t runs = 0, solved = 0, certified = 0, unsafe = 0, simplified_unsafe = 0;
  double time_median_s = kNaN, time_p90_s = kNaN;
  double length_ratio = kNaN, simplified_ratio = kNaN, smoothed_ratio = kNaN;  // medians, / grid reference
  double queries_median = kNaN, tree_median = kNaN, min_clearance_median_m = kNaN, worst_clearance_m = kNaN;
};

std::vector<Summary> summarise(const std::vector<Run>& runs) {
  std::vector<Summary> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::vector<std::vector<const Run*>> groups;
  for (const auto& r : runs) {
    auto key = std::make_pair(r.set, r.planner);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, groups.size()).first;
      groups.emplace_back();
      out.push_back({});
      out.back().set = r.set;
      out.back().planner = r.planner;
    }
    groups[it->second].push_back(&r);
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Summary& s = out[g];
    std::vector<double> t, len, simp, smooth, qs, tree, clr;
    s.worst_clearance_m = std::numeric_limits<double>::infinity();
    for (const Run* r : groups[g]) {
      ++s.runs;
      if (!r->solved) continue;
      ++s.solved;
      t.push_back(r->time_s);
      qs.push_back(double(r->queries));
      tree.push_back(double(r->tree_size));
      clr.push_back(r->min_clearance_m);
      s.worst_clearance_m = std::min(s.worst_clearance_m, r->min_clearance_m);
      len.push_back(r->length_m / r->reference_m);
      if (r->certified)
        ++s.certified;
      else
        ++s.unsafe;
      if (std::isfinite(r->simplified_m)) {
        simp.push_back(r->simplified_m / r->reference_m);
        if (!r->simplified_certified) ++s.simplified_unsafe;
      }
      if (std::isfinite(r->smoothed_m)) smooth.push_back(r->smoothed_m / r->reference_m);
    }
    if (!std::isfinite(s.worst_clearance_m)) s.worst_clearance_m = kNaN;
    s.time_median_s = interpolatedQuantile(t, 0.5);
    s.time_p90_s = interpolatedQuantile(t, 0.9);
    s.length_ratio = interpolatedQuantile(len, 0.5);
    s.simplified_ratio = interpolatedQuantile(simp, 0.5);
    s.smoothed_ratio = interpolatedQuantile(smooth, 0.5);
    s.queries_median = interpolatedQuantile(qs, 0.5);
    s.tree_median = interpolatedQuantile(tree, 0.5);
    s.min_clearance_median_m = interpolatedQuantile(clr, 0.5);
  }
  return out;
}

std::string runsCsv(const std::vector<Run>& runs) {
  std::string o =
      "set,planner,query,seed,status,solved,certified,time_s,length_m,reference_m,simplified_m,simplified_certified,"
      "smoothed_m,min_clearance_m,collision_queries,tree_size\n";
  for (const auto& r : runs) {
    o += r.set + "," + r.planner + "," + std::to_string(r.query) + "," + std::to_string(r.seed) + "," + r.status + "," +
         (r.solved ? "1" : "0") + "," + (r.certified ? "1" : "0") + "," + fmt(r.time_s, 6) + "," + fmt(r.length_m, 7) +
         "," + fmt(r.reference_m, 7) + "," + fmt(r.simplified_m, 7) + "," + (r.simplified_certified ? "1" : "0") + "," +
         fmt(r.smoothed_m, 7) + "," + fmt(r.min_clearance_m, 5) + "," + std::to_string(r.queries) + "," +
         std::to_string(r.tree_size) + "\n";
  }
  return o;
}

Json summaryJson(const Summary& s) {
  Json j = Json::object();
  j.set("set", s.set).set("planner", s.planner).set("runs", s.runs).set("solved", s.solved);
  j.set("certified", s.certified).set("unsafe", s.unsafe).set("simplified_unsafe", s.simplified_unsafe);
  j.set("success_rate", s.runs ? double(s.certified) / double(s.runs) : 0.0);
  j.set("time_median_s", s.time_median_s).set("time_p90_s", s.time_p90_s);
  j.set("length_ratio_median", s.length_ratio).set("simplified_ratio_median", s.simplified_ratio);
  j.set("smoothed_ratio_median", s.smoothed_ratio).set("collision_queries_median", s.queries_median);
  j.set("tree_size_median", s.tree_median).set("min_clearance_median_m", s.min_clearance_median_m);
  j.set("worst_clearance_m", s.worst_clearance_m);
  return j;
}

std::string summaryTable(const std::vector<Summary>& sums) {
  std::string o =
      "| set | planner | success (certified) | unsafe | time median / p90 [ms] | length / ref raw | OMPL simplified | "
      "smoothed | queries (median) | tree (median) | min clearance median / worst [m] |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : sums) {
    char buf[512];
    std::snprintf(
        buf, sizeof buf, "| %s | %s | %zu/%zu (%.0f %%) | %zu%s | %s / %s | %s | %s | %s | %s | %s | %s / %s |\n",
        s.set.c_str(), s.planner.c_str(), s.certified, s.runs,
        s.runs ? 100.0 * double(s.certified) / double(s.runs) : 0.0, s.unsafe,
        s.simplified_unsafe ? (" (+" + std::to_string(s.simplified_unsafe) + " simpl.)").c_str() : "",
        fmt(s.time_median_s * 1e3, 3).c_str(), fmt(s.time_p90_s * 1e3, 3).c_str(), fmt(s.length_ratio, 3).c_str(),
        fmt(s.simplified_ratio, 3).c_str(), fmt(s.smoothed_ratio, 3).c_str(), fmt(s.queries_median, 3).c_str(),
        fmt(s.tree_median, 3).c_str(), fmt(s.min_clearance_median_m, 3).c_str(), fmt(s.worst_clearance_m, 3).c_str());
    o += buf;
  }
  return o;
}

/// The chart titles' map: the file (or directory) names of --map, joined by ", ".
std::string mapFileNames(const cli::Args& args) {
  std::string names;
  for (const std::string& m : args.all("map")) {
    const std::filesystem::path p = std::filesystem::path(m).lexically_normal();
    const std::string name = p.has_filename() ? p.filename().string() : p.parent_path().filename().string();
    names += (names.empty() ? "" : ", ") + name;
  }
  return names;
}

std::string colorOf(const std::string& planner) {
  if (planner.rfind("torrt", 0) == 0) return "#2ca02c";
  if (planner.find("/ours") != std::string::npos) return "#1f77b4";
  return "#ff7f0e";
}
CheckerPtr planningChecker(const MapModeOptions& o, const MapPtr& map, const CheckerOptions& c,
                           const CheckerPtr& kdtree) {
  if (o.planning_checker == "grid") {
    DistanceGridOptions go;
    go.cell_m = o.planning_cell_m;
    return makeDistanceGridChecker(map, c, go);
  }
  if (o.planning_checker == "octomap") {
    OctomapOptions oo;
    oo.resolution_m = o.planning_cell_m > 0 ? o.planning_cell_m : oo.resolution_m;
    return makeOctomapChecker(map, c, oo);
  }
  return kdtree;
}

Json setsJson(const std::vector<QuerySet>& sets) {
  Json jsets = Json::array();
  for (const auto& qs : sets) {
    Json j = Json::object();
    j.set("name", qs.name).set("queries", qs.queries.size()).set("generation_s", qs.generation_s);
    j.set("cspace_top_z_local_m", qs.checker->cspace().max_m.z());
    Json jq = Json::array();
    for (const auto& q : qs.queries) {
      Json e = Json::object();
      e.set("start", Json::array({q.start.x(), q.start.y(), q.start.z()}));
      e.set("goal", Json::array({q.goal.x(), q.goal.y(), q.goal.z()}));
      e.set("reference_length_m", q.reference_length_m);
      jq.push(e);
    }
    j.set("query_list", jq);
    jsets.push(j);
  }
  return jsets;
}

Json optionsJson(const MapModeOptions& o) {
  const BenchContext& ctx = o.ctx;
  Json jopt = Json::object();
  jopt.set("max_time_s", ctx.max_time_s).set("smooth", ctx.smooth).set("ompl_resolution", ctx.resolution);
  jopt.set("shortcut_margin_m", ctx.shortcut_margin_m ? Json(*ctx.shortcut_margin_m) : Json("default"));
  jopt.set("smooth_passes", ctx.smooth_passes).set("runs_per_query", o.runs_per_query);
  jopt.set("planning_checker", o.planning_checker).set("planning_cell_m", o.planning_cell_m);
  jopt.set("min_query_distance_m", o.min_query_distance_m).set("grid_cell_m", o.grid_cell_m);
  jopt.set("ceiling_above_ground_m", o.ceiling_above_ground_m);
  return jopt;
}

}  // namespace

int plannersMode(BenchRun& run, const MapModeOptions& o, const BenchMap& bm) {
  const BenchContext& ctx = o.ctx;
  const auto planners = selectPlanners(o.planners);
  // ---- query sets: same queries, C-space and S for every planner
  std::vector<QuerySet> sets;
  for (const std::string name : {"open", "low"}) {
    if (o.set != "both" && o.set != name) continue;
    QuerySet qs;
    qs.name = name;
    CheckerOptions c = bm.options;
    if (name == "low")
      c.cspace.max_m.z() = std::min(c.cspace.max_m.z(), bm.map->bounds().min_m.z() + o.ceiling_above_ground_m);
    qs.checker = makeKdTreeChecker(bm.map, c);
    qs.planning = planningChecker(o, bm.map, c, qs.checker);
    const auto t0 = Clock::now();
    qs.queries = feasibleQueries(*qs.checker, o.queries, o.min_query_distance_m, o.grid_cell_m, run.seed);
    qs.generation_s = since(t0);
    if (!run.quiet)
      std::cout << "set " << name << ": " << qs.queries.size() << " feasible queries (generated in "
                << fmt(qs.generation_s, 3) << " s), C-space z <= " << fmt(c.cspace.max_m.z(), 4) << " (local)\n";
    if (qs.queries.empty()) {
      std::cerr << "torrt_bench: error: no feasible query pair >= " << o.min_query_distance_m << " m apart in set "
                << name << "\n";
      return cli::kExitNoResult;
    }
    sets.push_back(std::move(qs));
  }

  std::vector<Run> runs;
  std::vector<AnytimeCurve> curves;
  std::size_t total = 0;
  for (const auto& qs : sets) total += qs.queries.size() * planners.size() * o.runs_per_query;
  Progress bar(total, !run.quiet);
  for (const auto& qs : sets) {
#if TORRT_HAVE_OMPL
    const OmplSetups setups{omplx::setupCertified(qs.planning),
                            omplx::setupAsUsersDo(bm.map, qs.checker->cspace(), ctx.safe_distance_m, ctx.resolution)};
#else
    const OmplSetups setups{};
#endif
    for (std::size_t qi = 0; qi < qs.queries.size(); ++qi) {
      const Query& q = qs.queries[qi];
      for (std::size_t rep = 0; rep < o.runs_per_query; ++rep) {
        for (const auto& spec : planners) {
          Run r;
          // Run rep of query qi: seed + qi + 1000 rep (torrt); OMPL's global stream just goes on.
          const std::uint64_t run_seed = run.seed + qi + 1000ULL * rep;
          if (spec.family == "torrt") r = runTorrt(ctx, qs.planning, qs.checker, spec, q, run_seed);
#if TORRT_HAVE_OMPL
          else
            r = runOmpl(ctx, qs.checker, setups, spec, q, run_seed);
#endif
          r.set = qs.name;
          r.query = qi;
          r.reference_m = q.reference_length_m;
          runs.push_back(r);
          bar.step(qs.name + " " + spec.id);
        }
      }
    }
    if (o.anytime_s) {
      auto c = anytimeCurves(ctx, qs, setups, *o.anytime_s, run.seed, !run.quiet);
      curves.insert(curves.end(), c.begin(), c.end());
    }
  }

  // ---- outputs
  const auto sums = summarise(runs);
  run.root.set("mode", "planners").set("options", optionsJson(o)).set("sets", setsJson(sets));
  Json jsum = Json::array();
  for (const auto& s : sums) jsum.push(summaryJson(s));
  run.root.set("summary", jsum);
  std::string table = summaryTable(sums);
  if (o.anytime_s)
    table += "\nAnytime: median best length / grid reference (queries with a solution by then)\n\n" +
             addAnytimeOutputs(curves, *o.anytime_s, run.outputs);
  for (const auto& qs : sets) {
    std::vector<SvgBar> bars;
    for (const auto& s : sums)
      if (s.set == qs.name) {
        const double pct = s.runs ? 100.0 * double(s.certified) / double(s.runs) : 0.0;
        bars.push_back({s.planner + " (" + fmt(pct, 3) + " % safe)", s.time_median_s * 1e3, colorOf(s.planner)});
      }
    SvgBarChartOptions chart;
    chart.title = "median time to first solution, " + qs.name + " set, " + mapFileNames(run.args) + " (log scale)";
    chart.unit = "ms";
    run.outputs.add(cli::out::timeChartSvg(qs.name), svgLogBarChart(bars, chart));
  }
  run.outputs.add(cli::out::kResultsCsv, runsCsv(runs));
  commitResults(run, cli::out::kSummaryMd, table);
  if (!run.quiet)
    std::cout << "wrote "
              << cli::wroteLine(run.outputs.directory(), {cli::out::kResultsCsv, cli::out::kResultsJson,
                                                          cli::out::kSummaryMd, cli::out::timeChartSvg("*")})
              << "\n";
  return cli::kExitOk;
}

}  // namespace torrt::bench
