// torrt_bench: planner, map-representation and Warframe comparisons (issue 5). See docs/bench.md.
// Thin: parse, call the library (and OMPL through torrt_ompl), write results.csv / results.json /
// SVG charts. Exit codes as the other apps (2 usage, 3 file, 1 internal).
#include "common/cli.hpp"

#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/collision/octomap_checker.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/torrt.hpp"

#if TORRT_HAVE_OMPL
#include "torrt/ompl/adaptor.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <unistd.h>

using namespace torrt;
using namespace torrt::cli;
using Clock = std::chrono::steady_clock;

namespace {

const char* kUsage =
    "usage: torrt_bench --map FILE [options]          planner comparison (torrt vs OMPL) on one map\n"
    "       torrt_bench --map FILE --compare-backends  kd-tree vs OctoMap vs the plain nearest-point rule\n"
    "       torrt_bench --warframe DIR [--problems N]  Warframe voxel benchmark (known optimal lengths)\n"
    "Writes DIR/results.csv, results.json and SVG charts (see docs/bench.md).\n\noptions:\n";

std::vector<FlagSpec> flags() {
  return {
      {"map", "FILE", "map file (.ply .pcd .xyz .txt .csv .3dmap)"},
      {"map-kind", "KIND", "airborne (default) or full3d"},
      {"queries", "N", "queries per set, feasibleQueries with ends >= 100 m apart (default 20)"},
      {"runs-per-query", "N", "runs of every planner on every query (torrt seeds seed + q + 1000 r; default 1)"},
      {"min-query-distance", "M", "minimum start-goal distance [m] (default 100)"},
      {"seed", "N", "query-set, planner and smoothing seed; OMPL's global seed (default 1)"},
      {"set", "NAME", "open | low | both (default both)"},
      {"ceiling-above-ground", "M", "low-altitude set: C-space top this far above the lowest point (default 14)"},
      {"max-time", "S", "per-query planning budget [s] (default 2)"},
      {"planners", "LIST", "comma list: all | torrt | ompl | a family (RRT, RRTConnect, RRTstar, InformedRRTstar, "
                           "BITstar) | an id such as RRTConnect/users (default all)"},
      {"smooth", "", "shortcut-smooth every certified path (SmootherKind::Shortcut, same checker)"},
      {"shortcut-margin", "M", "with --smooth: extra clearance the shortcuts keep beyond S [m] (default: the smoother's, 0.25 S)"},
      {"smooth-passes", "N", "with --smooth: repeated shortcut passes, each on the last one's waypoints (default 1)"},
      {"step-size", "M", "torrt StepSize [m] (default 5, the paper's)"},
      {"safe-dist", "M", "safe distance S [m] (default 3, the paper's)"},
      {"resolution", "F", "OMPL 'as users do' state validity checking resolution, fraction of the extent (default 0.01)"},
      {"grid-cell", "M", "lattice cell of the feasibility proof of each query [m] (default 2.5)"},
      {"anytime", "S", "also run the anytime comparison with this budget per query [s]"},
      {"planning-checker", "KIND", "what torrt and OMPL/ours plan with: kdtree (default), grid or octomap; queries and "
                                   "re-verification always use the kd-tree checker"},
      {"planning-cell", "M", "cell (grid, default S/6) or leaf size (octomap, default 0.25) of --planning-checker [m]"},
      {"compare-backends", "", "map-representation comparison instead of planning"},
      {"octree-resolutions", "LIST", "OctoMap leaf sizes for --compare-backends [m] (default 0.1,0.25,0.5)"},
      {"grid-cells", "LIST", "distance-grid cell sizes for --compare-backends [m] (default 1,0.5)"},
      {"backend-points", "N", "random points for --compare-backends agreement and timing (default 1000)"},
      {"warframe", "DIR", "Warframe folder with *.3dmap and *.3dmap.3dscen"},
      {"problems", "N", "Warframe problems per map, a seeded sample (default 50)"},
      {"warframe-safe-dist", "V", "Warframe safe distance in voxels, in [0.867, 1) (default 0.9)"},
      {"warframe-step", "V", "Warframe StepSize in voxels (default 4)"},
      {"warframe-time", "S", "Warframe budget per problem [s] (default 1)"},
      {"warframe-restarts", "N", "Warframe anytime: up to N seeded solves within the budget, shortest kept (default 10)"},
      {"warframe-passes", "N", "Warframe: up to N shortcut passes, while each shortens by > 0.1 % (default 5)"},
      {"out", "DIR", "output directory (default bench_out)"},
      {"quiet", "", "no progress bar and no summary on stdout"},
      {"help", "", "this text"},
  };
}

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

std::string fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Resident set size [bytes] from /proc/self/statm (0 where unavailable).
double residentBytes() {
  std::ifstream f("/proc/self/statm");
  double total = 0, resident = 0;
  if (!(f >> total >> resident)) return 0;
  return resident * 4096.0;
}

// ------------------------------------------------------------------ progress bar (stderr)

class Progress {
 public:
  Progress(std::size_t total, bool enabled)
      : total_(total), enabled_(enabled && total > 0), tty_(isatty(fileno(stderr)) != 0) {}
  void step(const std::string& what) {
    ++done_;
    if (!enabled_) return;
    if (!tty_) {  // a log file: one line per 10 %
      if (done_ * 10 / total_ != (done_ - 1) * 10 / total_) std::fprintf(stderr, "%zu/%zu %s\n", done_, total_, what.c_str());
      return;
    }
    const int width = 30;
    const int filled = static_cast<int>(width * static_cast<double>(done_) / static_cast<double>(total_));
    std::string bar(static_cast<std::size_t>(filled), '=');
    bar.resize(width, ' ');
    std::fprintf(stderr, "\r[%s] %zu/%zu %-40.40s", bar.c_str(), done_, total_, what.c_str());
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::size_t total_, done_ = 0;
  bool enabled_, tty_;
};

// ------------------------------------------------------------------ SVG bar chart (log scale)

struct Bar {
  std::string label;
  double value = kNaN;  // > 0; non-finite = "no solution"
  std::string color = "#1f77b4";
};

std::string svgBarChart(const std::string& title, const std::string& unit, const std::vector<Bar>& bars) {
  const int label_w = 260, plot_w = 520, row_h = 22, top = 50;
  const int h = top + row_h * static_cast<int>(bars.size()) + 50;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& b : bars)
    if (std::isfinite(b.value) && b.value > 0) {
      lo = std::min(lo, b.value);
      hi = std::max(hi, b.value);
    }
  if (!std::isfinite(lo)) lo = hi = 1;
  const double d0 = std::floor(std::log10(lo)), d1 = std::max(d0 + 1, std::ceil(std::log10(hi)));
  auto xOf = [&](double v) { return label_w + plot_w * (std::log10(v) - d0) / (d1 - d0); };
  std::ostringstream o;
  char buf[512];
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << label_w + plot_w + 80 << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"10\" y=\"24\" font-size=\"15\">" << title << "</text>\n";
  for (double d = d0; d <= d1 + 1e-9; d += 1) {
    const double x = xOf(std::pow(10.0, d));
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.2f\" y1=\"%d\" x2=\"%.2f\" y2=\"%d\" stroke=\"#ccc\"/>\n"
                  "<text x=\"%.2f\" y=\"%d\" text-anchor=\"middle\">%g %s</text>\n",
                  x, top - 5, x, h - 40, x, h - 25, std::pow(10.0, d), unit.c_str());
    o << buf;
  }
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int y = top + row_h * static_cast<int>(i);
    std::snprintf(buf, sizeof buf, "<text x=\"%d\" y=\"%d\" text-anchor=\"end\">%s</text>\n", label_w - 8, y + 15,
                  bars[i].label.c_str());
    o << buf;
    if (std::isfinite(bars[i].value) && bars[i].value > 0) {
      const double x = xOf(bars[i].value);
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%d\" y=\"%d\" width=\"%.2f\" height=\"%d\" fill=\"%s\"/>\n"
                    "<text x=\"%.2f\" y=\"%d\">%s</text>\n",
                    label_w, y + 3, std::max(1.0, x - label_w), row_h - 6, bars[i].color.c_str(), x + 4, y + 15,
                    fmt(bars[i].value, 3).c_str());
    } else {
      std::snprintf(buf, sizeof buf, "<text x=\"%d\" y=\"%d\" fill=\"#a00\">no solution</text>\n", label_w + 4, y + 15);
    }
    o << buf;
  }
  o << "</svg>\n";
  return o.str();
}

// ------------------------------------------------------------------ planners

struct PlannerSpec {
  std::string id;      // e.g. "torrt p_g=0.1", "RRTConnect/users"
  std::string family;  // torrt, RRT, RRTConnect, RRTstar, InformedRRTstar, BITstar
  double goal_bias = 0.1;
  bool bidirectional = false;
  bool ours = true;  // OMPL: certified adaptor (true) or "as users do" (false)
};

std::vector<PlannerSpec> allPlanners() {
  std::vector<PlannerSpec> v;
  for (double pg : {0.0, 0.1, 0.5}) v.push_back({"torrt p_g=" + fmt(pg), "torrt", pg, false, true});
  v.push_back({"torrt bidir p_g=0.1", "torrt", 0.1, true, true});
#if TORRT_HAVE_OMPL
  for (const char* f : {"RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar"})
    for (bool ours : {true, false}) v.push_back({std::string(f) + (ours ? "/ours" : "/users"), f, 0, false, ours});
#endif
  return v;
}

std::vector<PlannerSpec> selectPlanners(const std::string& list) {
  const auto all = allPlanners();
  std::vector<PlannerSpec> out;
  for (const auto& tok : splitList(list)) {
    const std::string t = lower(tok);
    bool any = false;
    for (const auto& p : all) {
      const bool match = t == "all" || t == lower(p.id) || t == lower(p.family) ||
                         (t == "ompl" && p.family != "torrt") ||
                         (t == "ours" && p.family != "torrt" && p.ours) || (t == "users" && !p.ours);
      if (!match) continue;
      any = true;
      if (std::none_of(out.begin(), out.end(), [&](const PlannerSpec& q) { return q.id == p.id; })) out.push_back(p);
    }
    if (!any) {
#if TORRT_HAVE_OMPL
      throw UsageError("--planners: '" + tok + "' is not a planner (all, torrt, ompl, ours, users, RRT, RRTConnect, "
                       "RRTstar, InformedRRTstar, BITstar, or an id like RRTConnect/users)");
#else
      throw UsageError("--planners: '" + tok + "' is not a planner (this build has no OMPL: only all, torrt)");
#endif
    }
  }
  if (out.empty()) throw UsageError("--planners: empty list");
  return out;
}

struct Run {
  std::string set, planner;
  std::size_t query = 0;
  std::uint64_t seed = 0;
  bool solved = false;     // the planner reported an exact solution
  bool certified = false;  // re-verified by torrt's certified checker (every edge)
  double time_s = kNaN;
  double length_m = kNaN, reference_m = kNaN;
  double simplified_m = kNaN;       // OMPL's PathSimplifier (OMPL planners only)
  bool simplified_certified = false;
  double smoothed_m = kNaN;         // smoothPath(Shortcut) on the certified path
  double min_clearance_m = kNaN;    // sampled every 0.25 m with clearanceExact (certified checker)
  std::uint64_t queries = 0;        // clearance / kd-tree distance evaluations
  std::size_t tree_size = 0;
  std::string status;
};

/// Clearance along the polyline every spacing_m (tightest bound of the backend).
double sampledMinClearance(const CollisionChecker& cc, const Path& path, double spacing_m) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m)));
    for (int k = 0; k <= n; ++k) best = std::min(best, cc.clearanceExact(path[i] + (path[i + 1] - path[i]) * (double(k) / n)));
  }
  return best;
}

/// Every edge certified by checkSegment (the same test torrt_plan re-runs before writing).
bool pathCertified(const CollisionChecker& cc, const Path& path) {
  if (path.size() < 2) return false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!cc.checkSegment(path[i], path[i + 1]).free) return false;
  return true;
}

struct BenchContext {
  MapPtr map;
  double step_size_m = 5, safe_distance_m = 3, resolution = 0.01, max_time_s = 2;
  bool smooth = false;
  std::optional<double> shortcut_margin_m;  // unset: the smoother's default (0.25 S)
  int smooth_passes = 1;
  std::uint64_t seed = 1;
};

void finishPath(const BenchContext& ctx, const CollisionChecker& cc, const Path& path, Run& run) {
  run.length_m = pathLength(path);
  run.certified = pathCertified(cc, path);
  run.min_clearance_m = sampledMinClearance(cc, path, 0.25);
  if (ctx.smooth && run.certified && path.size() >= 2) {
    SmoothingOptions so;
    so.kind = SmootherKind::Shortcut;
    if (ctx.shortcut_margin_m) so.shortcut.margin_m = *ctx.shortcut_margin_m;
    // Pass k smooths pass k-1's waypoints with a new seed; the default is the single pass.
    Path cur = path;
    for (int pass = 0; pass < ctx.smooth_passes; ++pass) {
      so.shortcut.seed = run.seed + 7919ULL * static_cast<std::uint64_t>(pass);
      const SmoothingResult sr = smoothPath(cur, cc, so);
      if (!(sr.ok() || sr.status == SmoothingStatus::RepairFailed) || sr.waypoints.size() < 2) break;
      if (std::isfinite(run.smoothed_m) && !(sr.length_after_m < run.smoothed_m)) break;
      run.smoothed_m = sr.length_after_m;
      cur = sr.waypoints;
    }
  }
}

/// `cc` plans; `verify` (torrt's kd-tree checker) re-verifies and smooths.
Run runTorrt(const BenchContext& ctx, const CheckerPtr& cc, const CheckerPtr& verify, const PlannerSpec& spec,
             const Query& q, std::uint64_t seed) {
  Run run;
  run.planner = spec.id;
  run.seed = seed;
  RrtOptions ro;
  ro.step_size_m = ctx.step_size_m;
  ro.goal_bias = spec.goal_bias;
  ro.bidirectional = spec.bidirectional;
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

ob::PlannerPtr makeOmplPlanner(const std::string& family, const ob::SpaceInformationPtr& si) {
  if (family == "RRT") return std::make_shared<og::RRT>(si);
  if (family == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (family == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (family == "InformedRRTstar") return std::make_shared<og::InformedRRTstar>(si);
  if (family == "BITstar") return std::make_shared<og::BITstar>(si);
  throw InvalidArgument("planner family: '" + family + "' unknown");
}

struct OmplSetups {
  omplx::OmplSetup ours, users;
};

/// One OMPL solve to the first exact solution (or the budget). `anytime_s` > 0: run the whole
/// budget instead and record the best length over time in `curve` (time [s], length [m]).
Run runOmpl(const BenchContext& ctx, const CheckerPtr& cc, const OmplSetups& setups, const PlannerSpec& spec,
            const Query& q, std::uint64_t seed, double anytime_s = 0,
            std::vector<std::pair<double, double>>* curve = nullptr) {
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
      anytime_s > 0 ? ob::timedPlannerTerminationCondition(anytime_s)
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
  run.simplified_certified = pathCertified(*cc, sp);
  return run;
}
#endif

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
      if (r->certified) ++s.certified;
      else ++s.unsafe;
      if (std::isfinite(r->simplified_m)) {
        simp.push_back(r->simplified_m / r->reference_m);
        if (!r->simplified_certified) ++s.simplified_unsafe;
      }
      if (std::isfinite(r->smoothed_m)) smooth.push_back(r->smoothed_m / r->reference_m);
    }
    if (!std::isfinite(s.worst_clearance_m)) s.worst_clearance_m = kNaN;
    s.time_median_s = quantile(t, 0.5);
    s.time_p90_s = quantile(t, 0.9);
    s.length_ratio = quantile(len, 0.5);
    s.simplified_ratio = quantile(simp, 0.5);
    s.smoothed_ratio = quantile(smooth, 0.5);
    s.queries_median = quantile(qs, 0.5);
    s.tree_median = quantile(tree, 0.5);
    s.min_clearance_median_m = quantile(clr, 0.5);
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
    std::snprintf(buf, sizeof buf, "| %s | %s | %zu/%zu (%.0f %%) | %zu%s | %s / %s | %s | %s | %s | %s | %s | %s / %s |\n",
                  s.set.c_str(), s.planner.c_str(), s.certified, s.runs,
                  s.runs ? 100.0 * double(s.certified) / double(s.runs) : 0.0, s.unsafe,
                  s.simplified_unsafe ? (" (+" + std::to_string(s.simplified_unsafe) + " simpl.)").c_str() : "",
                  fmt(s.time_median_s * 1e3, 3).c_str(), fmt(s.time_p90_s * 1e3, 3).c_str(), fmt(s.length_ratio, 3).c_str(),
                  fmt(s.simplified_ratio, 3).c_str(), fmt(s.smoothed_ratio, 3).c_str(), fmt(s.queries_median, 3).c_str(),
                  fmt(s.tree_median, 3).c_str(), fmt(s.min_clearance_median_m, 3).c_str(),
                  fmt(s.worst_clearance_m, 3).c_str());
    o += buf;
  }
  return o;
}

std::string colorOf(const std::string& planner) {
  if (planner.rfind("torrt", 0) == 0) return "#2ca02c";
  if (planner.find("/ours") != std::string::npos) return "#1f77b4";
  return "#ff7f0e";
}

// ------------------------------------------------------------------ map-representation comparison

/// Exact distance to the obstacle set by scanning every point (and the column rule if airborne).
double bruteClearance(const std::vector<Vec3f>& pts, MapKind kind, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  const float px = static_cast<float>(p.x()), py = static_cast<float>(p.y()), pz = static_cast<float>(p.z());
  for (const auto& q : pts) {
    const float dx = q.x() - px, dy = q.y() - py, dz = q.z() - pz;
    double d2 = double(dx) * dx + double(dy) * dy;
    if (!(kind == MapKind::Airborne && q.z() >= pz)) d2 += double(dz) * dz;
    best = std::min(best, d2);
  }
  return std::sqrt(best);
}

struct BackendRow {
  std::string name;
  double build_s = kNaN, memory_mb = kNaN, point_us = kNaN, segment_us = kNaN;
  double false_free = kNaN, false_occupied = kNaN, underestimate_median_m = kNaN;
  std::size_t exact_blocked = 0, exact_free = 0;
};

struct BackendInput {
  MapPtr map;
  CheckerOptions options;
  double map_load_s = 0, map_memory_mb = 0;
  std::vector<double> resolutions;
  std::vector<double> grid_cells;
  std::size_t points = 1000;
  std::uint64_t seed = 1;
  bool progress = true;
};

std::vector<BackendRow> compareBackends(const BackendInput& in) {
  const auto& map = in.map;
  const double s = in.options.safe_distance_m;
  Rng rng(in.seed);
  // Points in the map's own box (ground, roofs, streets, sky) and segments of 20 m from them.
  Aabb box = map->bounds();
  box.min_m = box.min_m.cwiseMax(in.options.cspace.min_m);
  box.max_m = box.max_m.cwiseMin(in.options.cspace.max_m);
  std::vector<Vec3> pts(in.points);
  for (auto& p : pts) p = uniformVec(rng, box.min_m, box.max_m);
  std::vector<std::pair<Vec3, Vec3>> segs;
  while (segs.size() < in.points) {
    const Vec3 a = uniformVec(rng, box.min_m, box.max_m);
    // z, y, x: the order GCC gave the one-expression form, so the backend tables reproduce.
    const double dz = rng.normal();
    const double dy = rng.normal();
    const double dx = rng.normal();
    const Vec3 d(dx, dy, dz);
    const Vec3 b = a + 20.0 * d.normalized();
    if (in.options.cspace.contains(b)) segs.emplace_back(a, b);
  }
  Progress bar(pts.size() / 50 + 2 + in.resolutions.size() + in.grid_cells.size(), in.progress);
  std::vector<double> exact(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    exact[i] = bruteClearance(map->points(), in.options.map_kind, pts[i]);
    if (i % 50 == 49) bar.step("brute force");
  }
  auto agreement = [&](BackendRow& row, const std::function<double(const Vec3&)>& clearance) {
    std::size_t ff = 0, fo = 0, blocked = 0, free_n = 0;
    std::vector<double> under;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double c = clearance(pts[i]);
      const bool exact_free = exact[i] >= s, says_free = c >= s;
      (exact_free ? free_n : blocked) += 1;
      if (says_free && !exact_free) ++ff;
      if (!says_free && exact_free) ++fo;
      if (exact[i] < 2 * s) under.push_back(exact[i] - c);
    }
    row.exact_blocked = blocked;
    row.exact_free = free_n;
    row.false_free = blocked ? double(ff) / double(blocked) : 0.0;
    row.false_occupied = free_n ? double(fo) / double(free_n) : 0.0;
    row.underestimate_median_m = quantile(under, 0.5);
  };
  auto timeChecker = [&](BackendRow& row, const CollisionChecker& cc) {
    auto t0 = Clock::now();
    double sink = 0;
    for (const auto& p : pts) sink += cc.clearance(p);
    row.point_us = since(t0) / double(pts.size()) * 1e6;
    t0 = Clock::now();
    std::size_t free_n = 0;
    for (const auto& [a, b] : segs) free_n += cc.checkSegment(a, b).free;
    row.segment_us = since(t0) / double(segs.size()) * 1e6;
    if (sink < -1) std::fprintf(stderr, "%zu\n", free_n);  // keeps the loops from being optimised away
  };
  std::vector<BackendRow> rows;
  {
    BackendRow row;
    row.name = in.options.map_kind == MapKind::Airborne ? "kd-tree + surface pyramid (torrt, certified)"
                                                        : "kd-tree (torrt, certified)";
    const double rss0 = residentBytes();
    const auto t0 = Clock::now();
    auto cc = makeKdTreeChecker(map, in.options);
    row.build_s = in.map_load_s + since(t0);
    row.memory_mb = in.map_memory_mb + (residentBytes() - rss0) / 1e6;
    timeChecker(row, *cc);
    agreement(row, [&](const Vec3& p) { return cc->clearance(p); });  // what the planner is told
    rows.push_back(row);
    bar.step("kd-tree");
  }
  // A backend built here: its own build time, and its own size or the resident-set growth.
  auto measureBuilt = [&](const std::string& name, const std::string& step, const auto& build) {
    BackendRow row;
    row.name = name;
    const double rss0 = residentBytes();
    const auto t0 = Clock::now();
    auto cc = build();
    row.build_s = since(t0);
    row.memory_mb = std::max(double(cc->memoryBytes()), residentBytes() - rss0) / 1e6;
    timeChecker(row, *cc);
    agreement(row, [&](const Vec3& p) { return cc->clearance(p); });
    rows.push_back(row);
    bar.step(step);
  };
  for (double res : in.resolutions) {
    OctomapOptions oo;
    oo.resolution_m = res;
    measureBuilt("OctoMap " + fmt(res) + " m (certified)", "octomap " + fmt(res),
                 [&] { return makeOctomapChecker(map, in.options, oo); });
  }
  for (double cell : in.grid_cells) {
    DistanceGridOptions go;
    go.cell_m = cell;
    measureBuilt("distance grid " + fmt(cell) + " m (certified)", "distance grid " + fmt(cell),
                 [&] { return makeDistanceGridChecker(map, in.options, go); });
  }
  {
    BackendRow row;
    row.name = "nearest point only (as users do)";
    row.build_s = in.map_load_s;
    row.memory_mb = in.map_memory_mb;
    auto t0 = Clock::now();
    double sink = 0;
    for (const auto& p : pts) sink += map->nearestDistance(p);
    row.point_us = since(t0) / double(pts.size()) * 1e6 + (sink < -1 ? 1 : 0);
    agreement(row, [&](const Vec3& p) { return map->nearestDistance(p); });
    rows.push_back(row);
    bar.step("nearest point");
  }
  return rows;
}

std::string backendTable(const std::vector<BackendRow>& rows) {
  std::string o =
      "| backend | build [s] | memory [MB] | point query [us] | 20 m segment [us] | false free | false occupied | "
      "median underestimate [m] |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %s | %.2f %% (of %zu) | %.2f %% (of %zu) | %s |\n", r.name.c_str(),
                  fmt(r.build_s, 3).c_str(), fmt(r.memory_mb, 3).c_str(), fmt(r.point_us, 3).c_str(),
                  fmt(r.segment_us, 3).c_str(), 100 * r.false_free, r.exact_blocked, 100 * r.false_occupied, r.exact_free,
                  fmt(r.underestimate_median_m, 3).c_str());
    o += buf;
  }
  return o;
}

Json backendJson(const BackendRow& r) {
  Json j = Json::object();
  j.set("backend", r.name).set("build_s", r.build_s).set("memory_mb", r.memory_mb).set("point_query_us", r.point_us);
  j.set("segment_query_us", r.segment_us).set("false_free_rate", r.false_free).set("false_occupied_rate", r.false_occupied);
  j.set("exact_blocked_points", r.exact_blocked).set("exact_free_points", r.exact_free);
  j.set("underestimate_median_m", r.underestimate_median_m);
  return j;
}

// ------------------------------------------------------------------ Warframe

struct WarframeProblem {
  Vec3 start, goal;
  double optimal = 0;
};

struct WarframeRun {
  std::string map;
  std::size_t problem = 0;
  bool solved = false, certified = false;
  double time_s = kNaN, optimal = kNaN, raw = kNaN, smoothed = kNaN, straight = kNaN;
  std::string smoothing;  // smoothing status (or its message when not ok)
  int solves = 0;         // successful solves (the first + anytime restarts)
  double total_time_s = kNaN;
};

std::vector<WarframeProblem> readScenario(const std::string& path) {
  std::istringstream in(readTextFile(path, "scenario"));
  std::string line;
  std::vector<WarframeProblem> out;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty() || tok[0] == "version" || tok.size() == 1) continue;
    const std::size_t o = tok.size() == 9 ? 1 : 0;  // an optional leading map name
    if (tok.size() != 8 + o) throw IoError(path + ":" + std::to_string(line_no) + ": expected 8 numbers, got '" + line + "'");
    double v[8];
    for (int i = 0; i < 8; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(tok[o + static_cast<std::size_t>(i)].c_str(), &end);
      if (end == tok[o + static_cast<std::size_t>(i)].c_str() || *end != '\0' || !std::isfinite(v[i]))
        throw IoError(path + ":" + std::to_string(line_no) + ": '" + tok[o + static_cast<std::size_t>(i)] + "' is not a number");
    }
    out.push_back({Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), v[6]});
  }
  if (out.empty()) throw IoError(path + ": no problems");
  return out;
}

Vec3 voxelDims(const std::string& path) {
  std::ifstream f(path);
  std::string word;
  double x = 0, y = 0, z = 0;
  if (!(f >> word >> x >> y >> z) || word != "voxel" || !(x > 0 && y > 0 && z > 0))
    throw IoError(path + ": line 1: expected 'voxel X Y Z'");
  return {x, y, z};
}

struct WarframeInput {
  std::string dir;
  std::size_t problems = 50;
  double safe_voxels = 0.9, step_voxels = 4, time_s = 1;
  int smoothing_passes = 5;
  int restarts = 10;
  std::uint64_t seed = 1;
  bool progress = true;
};

std::vector<WarframeRun> runWarframe(const WarframeInput& in) {
  std::vector<std::string> maps;
  for (const auto& e : std::filesystem::directory_iterator(in.dir))
    if (e.path().extension() == ".3dmap") maps.push_back(e.path().string());
  std::sort(maps.begin(), maps.end());
  if (maps.empty()) throw IoError("--warframe: no .3dmap file in '" + in.dir + "'");
  Progress bar(maps.size() * in.problems, in.progress);
  std::vector<WarframeRun> runs;
  for (const auto& mp : maps) {
    const std::string scen = mp + ".3dscen";
    const auto problems = readScenario(scen);
    const Vec3 dims = voxelDims(mp);
    MapPtr map = loadMap(mp);
    CheckerOptions co;
    co.safe_distance_m = in.safe_voxels;
    co.map_kind = MapKind::Full3d;
    co.cspace = Aabb(Vec3::Zero(), dims - Vec3::Ones());
    auto cc = makeKdTreeChecker(map, co);
    // A seeded sample without replacement (partial Fisher-Yates).
    std::vector<std::size_t> idx(problems.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    Rng rng(in.seed);
    const std::size_t n = std::min(in.problems, idx.size());
    for (std::size_t i = 0; i < n; ++i) std::swap(idx[i], idx[i + rng.below(idx.size() - i)]);
    const std::string name = std::filesystem::path(mp).stem().string();
    for (std::size_t k = 0; k < n; ++k) {
      const auto& pr = problems[idx[k]];
      WarframeRun r;
      r.map = name;
      r.problem = idx[k];
      r.optimal = pr.optimal;
      r.straight = (pr.goal - pr.start).norm();
      // The first solve decides "solved within the budget"; then, anytime, further seeded
      // solves (up to `restarts` in all, inside the same budget) each shortcut in passes, and
      // the shortest certified result is kept: a shortcut cannot leave the homotopy class the
      // RRT picked, a new tree can.
      const auto t0 = Clock::now();
      for (int attempt = 0; attempt < in.restarts; ++attempt) {
        const double left = in.time_s - since(t0);
        if (left <= 0) break;
        RrtOptions ro;
        ro.step_size_m = in.step_voxels;
        ro.bidirectional = true;
        ro.seed = in.seed + k + 1000003ULL * static_cast<std::uint64_t>(attempt);
        ro.max_time_s = left;
        TargetRrt rrt(cc, ro);
        const PlanResult res = rrt.solve(pr.start, pr.goal);
        if (attempt == 0) r.time_s = since(t0);
        if (!res.solved()) continue;
        if (attempt == 0) {
          r.solved = r.time_s <= in.time_s;
          r.raw = res.length_m;
          r.certified = pathCertified(*cc, res.path);
          r.smoothed = res.length_m;
          r.smoothing = "ok";
        }
        ++r.solves;
        SmoothingOptions so;
        so.kind = SmootherKind::Shortcut;
        so.shortcut.margin_m = 0.0;  // tight voxel corridors: the certified S is the only margin
        so.shortcut.random_iterations = 300;
        // Repeated shortcut passes on the previous pass's waypoints (new seed each), while they
        // still shorten the path by > 0.1 %.
        Path cur = res.path;
        double cur_len = res.length_m;
        for (int pass = 0; pass < in.smoothing_passes; ++pass) {
          so.shortcut.seed = ro.seed + 7919ULL * static_cast<std::uint64_t>(pass);
          const SmoothingResult sr = smoothPath(cur, *cc, so);
          if (!(sr.ok() || sr.status == SmoothingStatus::RepairFailed) || sr.waypoints.size() < 2) {
            if (attempt == 0 && pass == 0) r.smoothing = toString(sr.status) + ": " + sr.message;
            break;
          }
          const double len = pathLength(sr.waypoints);
          const bool better = len < cur_len * (1 - 1e-3);
          if (len < cur_len) {
            cur_len = len;
            cur = sr.waypoints;
          }
          if (!better) break;
        }
        if (pathCertified(*cc, cur)) r.smoothed = std::min(r.smoothed, cur_len);
        else r.certified = false;
      }
      r.total_time_s = since(t0);
      for (auto& ch : r.smoothing)
        if (ch == ',' || ch == '\n') ch = ';';
      runs.push_back(r);
      bar.step(name + " #" + std::to_string(idx[k]));
    }
  }
  return runs;
}

std::string warframeTable(const std::vector<WarframeRun>& runs, double budget_s) {
  std::map<std::string, std::vector<const WarframeRun*>> by;
  for (const auto& r : runs) {
    by[r.map].push_back(&r);
    by["all"].push_back(&r);
  }
  std::string o =
      "| map | problems | solved within " + fmt(budget_s) +
      " s | time median / p90 [ms] | smoothed / optimum median (p90) | <= 1.02 x opt | raw / optimum median | "
      "straight line / optimum median |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, v] : by) {
    std::vector<double> t, ratio, raw, straight;
    std::size_t solved = 0, good = 0;
    for (const auto* r : v) {
      straight.push_back(r->straight / r->optimal);
      if (!r->solved) continue;
      ++solved;
      t.push_back(r->time_s * 1e3);
      ratio.push_back(r->smoothed / r->optimal);
      raw.push_back(r->raw / r->optimal);
      good += r->smoothed <= 1.02 * r->optimal;
    }
    char buf[512];
    std::snprintf(buf, sizeof buf, "| %s | %zu | %zu (%.1f %%) | %s / %s | %s (%s) | %.1f %% | %s | %s |\n", name.c_str(),
                  v.size(), solved, 100.0 * double(solved) / double(v.size()), fmt(quantile(t, 0.5), 3).c_str(),
                  fmt(quantile(t, 0.9), 3).c_str(), fmt(quantile(ratio, 0.5), 4).c_str(), fmt(quantile(ratio, 0.9), 4).c_str(),
                  solved ? 100.0 * double(good) / double(solved) : 0.0, fmt(quantile(raw, 0.5), 4).c_str(),
                  fmt(quantile(straight, 0.5), 4).c_str());
    o += buf;
  }
  return o;
}

// ------------------------------------------------------------------ anytime

struct AnytimeCurve {
  std::string set, planner;
  std::size_t query = 0;
  double reference_m = 0;
  std::vector<std::pair<double, double>> points;  // (time [s], best certified length so far [m])
};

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
      o += " " + fmt(quantile(ratios, 0.5), 4) + " (" + std::to_string(have) + "/" + std::to_string(v.size()) + ") |";
    }
    o += "\n";
  }
  return o;
}

// ------------------------------------------------------------------ main

struct QuerySet {
  std::string name;
  CheckerPtr checker;   // kd-tree: query generation, re-verification, smoothing
  CheckerPtr planning;  // what torrt and the certified OMPL adaptor plan with (--planning-checker)
  std::vector<Query> queries;
  double generation_s = 0;
};

int run(int argc, char** argv) {
  Args args("torrt_bench", flags());
  args.parse(argc, argv);
  if (args.has("help")) {
    std::cout << kUsage << args.help();
    return kExitOk;
  }
  const bool quiet = args.has("quiet");
  const std::string out_dir = args.str("out", "bench_out");
  const std::uint64_t seed = args.u64("seed", 1);
#if TORRT_HAVE_OMPL
  // OMPL's seed is process-global: set once, before any OMPL object exists (docs/bench.md).
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
#endif
  auto positive = [&](const std::string& flag, double def) {
    const double v = args.num(flag, def);
    if (!(v > 0)) throw UsageError("--" + flag + ": '" + args.str(flag) + "' must be > 0");
    return v;
  };
  OutputSet outputs(out_dir);
  Json root = Json::object();
  root.set("torrt_bench", "0.1.0");
  Json given = Json::object();
  for (const auto& [k, v] : args.given()) given.set(k, v);
  root.set("arguments", given);
  root.set("seed", seed);

  // ---- Warframe
  if (args.has("warframe")) {
    if (args.has("map")) throw UsageError("--warframe and --map are separate modes: give one");
    WarframeInput wi;
    wi.dir = args.str("warframe");
    if (!std::filesystem::is_directory(wi.dir)) throw IoError("--warframe: '" + wi.dir + "' is not a directory");
    wi.problems = static_cast<std::size_t>(args.u64("problems", 50));
    if (wi.problems == 0) throw UsageError("--problems: must be >= 1");
    wi.safe_voxels = args.num("warframe-safe-dist", 0.9);
    if (!(wi.safe_voxels >= std::sqrt(3.0) / 2 && wi.safe_voxels < 1.0))
      throw UsageError("--warframe-safe-dist: '" + args.str("warframe-safe-dist") + "' must be in [0.867, 1)");
    wi.step_voxels = positive("warframe-step", 4.0);
    wi.time_s = positive("warframe-time", 1.0);
    wi.smoothing_passes = static_cast<int>(args.u64("warframe-passes", 5));
    wi.restarts = static_cast<int>(args.u64("warframe-restarts", 10));
    if (wi.restarts < 1 || wi.restarts > 100000)
      throw UsageError("--warframe-restarts: '" + args.str("warframe-restarts") + "' must be in [1, 100000]");
    if (wi.smoothing_passes < 1 || wi.smoothing_passes > 100)
      throw UsageError("--warframe-passes: '" + args.str("warframe-passes") + "' must be in [1, 100]");
    wi.seed = seed;
    wi.progress = !quiet;
    const auto runs = runWarframe(wi);
    std::string csv = "map,problem,solved,certified,time_s,optimal,raw,smoothed,straight,smoothing,solves,total_time_s\n";
    Json jr = Json::array();
    for (const auto& r : runs) {
      csv += r.map + "," + std::to_string(r.problem) + "," + (r.solved ? "1" : "0") + "," + (r.certified ? "1" : "0") + "," +
             fmt(r.time_s, 6) + "," + fmt(r.optimal, 9) + "," + fmt(r.raw, 9) + "," + fmt(r.smoothed, 9) + "," +
             fmt(r.straight, 9) + "," + r.smoothing + "," + std::to_string(r.solves) + "," + fmt(r.total_time_s, 6) + "\n";
      Json j = Json::object();
      j.set("map", r.map).set("problem", r.problem).set("solved", r.solved).set("certified", r.certified);
      j.set("time_s", r.time_s).set("optimal", r.optimal).set("raw", r.raw).set("smoothed", r.smoothed);
      jr.push(j);
    }
    const std::string table = warframeTable(runs, wi.time_s);
    root.set("mode", "warframe").set("safe_distance_voxels", wi.safe_voxels).set("step_voxels", wi.step_voxels);
    root.set("budget_s", wi.time_s).set("runs", jr);
    outputs.add("warframe.csv", csv);
    outputs.add("warframe.md", table);
    outputs.add("results.json", root.dump());
    outputs.commit();
    if (!quiet) std::cout << table;
    return kExitOk;
  }

  if (!args.has("map")) throw UsageError("--map FILE (or --warframe DIR) is required; see --help");
  const MapKind kind = parseMapKind(args.str("map-kind", "airborne"), "--map-kind");
  BenchContext ctx;
  ctx.step_size_m = positive("step-size", 5.0);
  ctx.safe_distance_m = positive("safe-dist", 3.0);
  ctx.max_time_s = positive("max-time", 2.0);
  ctx.resolution = args.num("resolution", 0.01);
  if (!(ctx.resolution > 0 && ctx.resolution <= 1)) throw UsageError("--resolution: '" + args.str("resolution") + "' must be in (0, 1]");
  ctx.smooth = args.has("smooth");
  ctx.shortcut_margin_m = args.optNum("shortcut-margin");
  if (ctx.shortcut_margin_m && *ctx.shortcut_margin_m < 0)
    throw UsageError("--shortcut-margin: '" + args.str("shortcut-margin") + "' must be >= 0");
  {
    const std::uint64_t passes = args.u64("smooth-passes", 1);
    if (passes < 1 || passes > 100) throw UsageError("--smooth-passes: '" + args.str("smooth-passes") + "' must be in [1, 100]");
    ctx.smooth_passes = static_cast<int>(passes);
  }
  ctx.seed = seed;
  const std::size_t n_queries = static_cast<std::size_t>(args.u64("queries", 20));
  if (n_queries == 0) throw UsageError("--queries: must be >= 1");
  const std::size_t runs_per_query = static_cast<std::size_t>(args.u64("runs-per-query", 1));
  if (runs_per_query == 0 || runs_per_query > 1000)
    throw UsageError("--runs-per-query: '" + args.str("runs-per-query") + "' must be in [1, 1000]");
  const double min_dist = positive("min-query-distance", 100.0);
  const double grid_cell = positive("grid-cell", 2.5);
  const double ceiling_above = positive("ceiling-above-ground", 14.0);
  const std::string set_name = lower(args.str("set", "both"));
  if (set_name != "open" && set_name != "low" && set_name != "both")
    throw UsageError("--set: '" + args.str("set") + "' is not open, low or both");
  const auto planners = selectPlanners(args.str("planners", "all"));
  const std::string planning_checker = lower(args.str("planning-checker", "kdtree"));
  if (planning_checker != "kdtree" && planning_checker != "grid" && planning_checker != "octomap")
    throw UsageError("--planning-checker: '" + args.str("planning-checker") + "' is not kdtree, grid or octomap");
  const double planning_cell = args.num("planning-cell", 0.0);
  if (!(planning_cell >= 0)) throw UsageError("--planning-cell: '" + args.str("planning-cell") + "' must be >= 0");
  const std::optional<double> anytime = args.optNum("anytime");
  if (anytime && !(*anytime > 0)) throw UsageError("--anytime: '" + args.str("anytime") + "' must be > 0");
  std::vector<double> resolutions;
  for (const auto& t : splitList(args.str("octree-resolutions", "0.1,0.25,0.5"))) {
    const double r = parseNumber("--octree-resolutions", t);
    if (!(r > 0)) throw UsageError("--octree-resolutions: '" + t + "' must be > 0");
    resolutions.push_back(r);
  }
  std::vector<double> grid_cells;
  for (const auto& t : splitList(args.str("grid-cells", "1,0.5"))) {
    const double r = parseNumber("--grid-cells", t);
    if (!(r > 0)) throw UsageError("--grid-cells: '" + t + "' must be > 0");
    grid_cells.push_back(r);
  }

  // ---- map, analysis (C-space), the common checker options
  const double rss0 = residentBytes();
  auto t0 = Clock::now();
  ctx.map = loadMap(args.str("map"));
  const double load_s = since(t0);
  const double map_mb = (residentBytes() - rss0) / 1e6;
  AnalysisOptions ao;
  ao.map_kind = kind;
  ao.seed = seed;
  ao.step_size_m = ctx.step_size_m;
  ao.safe_distance_m = ctx.safe_distance_m;
  const MapAnalysis an = analyzeMap(*ctx.map, ao);
  if (!an.ok) {
    std::cerr << "torrt_bench: error: map " << ctx.map->source() << " is unusable: " << an.failure << "\n";
    return kExitMapUnusable;
  }
  CheckerOptions co;
  co.safe_distance_m = ctx.safe_distance_m;
  co.map_kind = kind;
  co.cspace = an.cspace;
  Json jmap = Json::object();
  jmap.set("file", args.str("map")).set("points", ctx.map->size()).set("kind", toString(kind));
  jmap.set("load_s", load_s).set("step_size_m", ctx.step_size_m).set("safe_distance_m", ctx.safe_distance_m);
  root.set("map", jmap);
  if (!quiet)
    std::cout << ctx.map->source() << ": " << ctx.map->size() << " points, loaded in " << fmt(load_s, 3) << " s; S = "
              << ctx.safe_distance_m << " m, StepSize = " << ctx.step_size_m << " m\n";

  if (args.has("compare-backends")) {
    BackendInput bi;
    bi.map = ctx.map;
    bi.options = co;
    bi.map_load_s = load_s;
    bi.map_memory_mb = map_mb;
    bi.resolutions = resolutions;
    bi.grid_cells = grid_cells;
    bi.points = static_cast<std::size_t>(args.u64("backend-points", 1000));
    if (bi.points == 0) throw UsageError("--backend-points: must be >= 1");
    bi.seed = seed;
    bi.progress = !quiet;
    const auto rows = compareBackends(bi);
    Json jr = Json::array();
    for (const auto& r : rows) jr.push(backendJson(r));
    root.set("mode", "compare-backends").set("backends", jr);
    const std::string table = backendTable(rows);
    outputs.add("backends.md", table);
    outputs.add("results.json", root.dump());
    outputs.commit();
    if (!quiet) std::cout << table;
    return kExitOk;
  }

  // ---- query sets: same queries, C-space and S for every planner
  std::vector<QuerySet> sets;
  for (const std::string name : {"open", "low"}) {
    if (set_name != "both" && set_name != name) continue;
    QuerySet qs;
    qs.name = name;
    CheckerOptions c = co;
    if (name == "low") c.cspace.max_m.z() = std::min(c.cspace.max_m.z(), ctx.map->bounds().min_m.z() + ceiling_above);
    qs.checker = makeKdTreeChecker(ctx.map, c);
    if (planning_checker == "kdtree") {
      qs.planning = qs.checker;
    } else if (planning_checker == "grid") {
      DistanceGridOptions go;
      go.cell_m = planning_cell;
      qs.planning = makeDistanceGridChecker(ctx.map, c, go);
    } else {
      OctomapOptions oo;
      oo.resolution_m = planning_cell > 0 ? planning_cell : oo.resolution_m;
      qs.planning = makeOctomapChecker(ctx.map, c, oo);
    }
    t0 = Clock::now();
    qs.queries = feasibleQueries(*qs.checker, n_queries, min_dist, grid_cell, seed);
    qs.generation_s = since(t0);
    if (!quiet)
      std::cout << "set " << name << ": " << qs.queries.size() << " feasible queries (generated in " << fmt(qs.generation_s, 3)
                << " s), C-space z <= " << fmt(c.cspace.max_m.z(), 4) << " (local)\n";
    if (qs.queries.empty()) {
      std::cerr << "torrt_bench: error: no feasible query pair >= " << min_dist << " m apart in set " << name << "\n";
      return kExitNoResult;
    }
    sets.push_back(std::move(qs));
  }

  std::vector<Run> runs;
  std::vector<AnytimeCurve> curves;
  std::size_t total = 0;
  for (const auto& qs : sets) total += qs.queries.size() * planners.size() * runs_per_query;
  Progress bar(total, !quiet);
  for (const auto& qs : sets) {
#if TORRT_HAVE_OMPL
    OmplSetups setups{omplx::setupCertified(qs.planning),
                      omplx::setupAsUsersDo(ctx.map, qs.checker->cspace(), ctx.safe_distance_m, ctx.resolution)};
#endif
    for (std::size_t qi = 0; qi < qs.queries.size(); ++qi) {
      const Query& q = qs.queries[qi];
      for (std::size_t rep = 0; rep < runs_per_query; ++rep) {
        for (const auto& spec : planners) {
          Run r;
          // Run rep of query qi: seed + qi + 1000 rep (torrt); OMPL's global stream just goes on.
          const std::uint64_t run_seed = seed + qi + 1000ULL * rep;
          if (spec.family == "torrt") r = runTorrt(ctx, qs.planning, qs.checker, spec, q, run_seed);
#if TORRT_HAVE_OMPL
          else r = runOmpl(ctx, qs.checker, setups, spec, q, run_seed);
#endif
          r.set = qs.name;
          r.query = qi;
          r.reference_m = q.reference_length_m;
          runs.push_back(r);
          bar.step(qs.name + " " + spec.id);
        }
      }
    }
    if (anytime) {
      Progress abar(qs.queries.size(), !quiet);
      for (std::size_t qi = 0; qi < qs.queries.size(); ++qi) {
        const Query& q = qs.queries[qi];
        AnytimeCurve c = torrtAnytime(ctx, qs.planning, q, *anytime, seed + qi);
        c.set = qs.name;
        c.query = qi;
        c.reference_m = q.reference_length_m;
        curves.push_back(c);
#if TORRT_HAVE_OMPL
        for (const char* fam : {"RRTstar", "InformedRRTstar", "BITstar"}) {
          PlannerSpec spec{std::string(fam) + "/ours", fam, 0, false, true};
          AnytimeCurve oc;
          runOmpl(ctx, qs.checker, setups, spec, q, seed + qi, *anytime, &oc.points);
          oc.set = qs.name;
          oc.planner = spec.id + " (anytime)";
          oc.query = qi;
          oc.reference_m = q.reference_length_m;
          curves.push_back(oc);
        }
#endif
        abar.step(qs.name + " anytime");
      }
    }
  }

  // ---- outputs
  const auto sums = summarise(runs);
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
  Json jopt = Json::object();
  jopt.set("max_time_s", ctx.max_time_s).set("smooth", ctx.smooth).set("ompl_resolution", ctx.resolution);
  jopt.set("shortcut_margin_m", ctx.shortcut_margin_m ? Json(*ctx.shortcut_margin_m) : Json("default"));
  jopt.set("smooth_passes", ctx.smooth_passes).set("runs_per_query", runs_per_query);
  jopt.set("planning_checker", planning_checker).set("planning_cell_m", planning_cell);
  jopt.set("min_query_distance_m", min_dist).set("grid_cell_m", grid_cell).set("ceiling_above_ground_m", ceiling_above);
  root.set("mode", "planners").set("options", jopt).set("sets", jsets);
  Json jsum = Json::array();
  for (const auto& s : sums) jsum.push(summaryJson(s));
  root.set("summary", jsum);
  std::string table = summaryTable(sums);
  if (anytime) {
    std::vector<double> cps;
    for (double t : {0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0})
      if (t < *anytime * 0.99) cps.push_back(t);
    cps.push_back(*anytime);
    const std::string at = anytimeTable(curves, cps);
    outputs.add("anytime.md", at);
    std::string csv = "set,planner,query,time_s,best_length_m,reference_m\n";
    for (const auto& c : curves)
      for (const auto& [t, l] : c.points)
        csv += c.set + "," + c.planner + "," + std::to_string(c.query) + "," + fmt(t, 6) + "," + fmt(l, 7) + "," +
               fmt(c.reference_m, 7) + "\n";
    outputs.add("anytime.csv", csv);
    table += "\nAnytime: median best length / grid reference (queries with a solution by then)\n\n" + at;
  }
  for (const auto& qs : sets) {
    std::vector<Bar> bars;
    for (const auto& s : sums)
      if (s.set == qs.name) {
        const double pct = s.runs ? 100.0 * double(s.certified) / double(s.runs) : 0.0;
        bars.push_back({s.planner + " (" + fmt(pct, 3) + " % safe)", s.time_median_s * 1e3, colorOf(s.planner)});
      }
    outputs.add("time_" + qs.name + ".svg",
                svgBarChart("median time to first solution, " + qs.name + " set, " +
                                std::filesystem::path(args.str("map")).filename().string() + " (log scale)",
                            "ms", bars));
  }
  outputs.add("results.csv", runsCsv(runs));
  outputs.add("summary.md", table);
  outputs.add("results.json", root.dump());
  outputs.commit();
  if (!quiet) std::cout << table << "wrote " << out_dir << "/results.csv, results.json, summary.md, time_*.svg\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "torrt_bench: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const InvalidArgument& e) {
    std::cerr << "torrt_bench: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const IoError& e) {
    std::cerr << "torrt_bench: error: " << e.what() << "\n";
    return kExitFile;
  } catch (const MapError& e) {
    std::cerr << "torrt_bench: error: " << e.what() << "\n";
    return kExitFile;
  } catch (const std::exception& e) {
    std::cerr << "torrt_bench: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
