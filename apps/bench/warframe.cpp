// The Warframe voxel benchmark (Brewer & Sturtevant 2018): every map of a folder with its
// scenario of problems of known optimal length; a seeded sample of problems per map.
#include "bench/modes.hpp"

#include "common/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace torrt::bench {
namespace {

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
  int smoothing_passes = 15;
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
    CheckerOptions co;  // the voxel grid itself, not an analysis: S in voxels, the grid as C-space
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
          r.certified = certifiedPath(*cc, res.path);
          r.smoothed = res.length_m;
          r.smoothing = "ok";
        }
        ++r.solves;
        SmoothingOptions so;
        so.shortcut.margin_m = 0.0;  // tight voxel corridors: the certified S is the only margin
        so.shortcut.random_iterations = 300;
        const ShortcutPasses sp = shortcutPasses(res.path, *cc, so, ro.seed, in.smoothing_passes);
        if (attempt == 0 && !sp.first_error.empty()) r.smoothing = sp.first_error;
        const Path& cur = sp.first_error.empty() ? sp.waypoints : res.path;
        const double cur_len = sp.first_error.empty() ? sp.length_m : res.length_m;
        if (certifiedPath(*cc, cur)) r.smoothed = std::min(r.smoothed, cur_len);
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
                  v.size(), solved, 100.0 * double(solved) / double(v.size()), fmt(interpolatedQuantile(t, 0.5), 3).c_str(),
                  fmt(interpolatedQuantile(t, 0.9), 3).c_str(), fmt(interpolatedQuantile(ratio, 0.5), 4).c_str(), fmt(interpolatedQuantile(ratio, 0.9), 4).c_str(),
                  solved ? 100.0 * double(good) / double(solved) : 0.0, fmt(interpolatedQuantile(raw, 0.5), 4).c_str(),
                  fmt(interpolatedQuantile(straight, 0.5), 4).c_str());
    o += buf;
  }
  return o;
}

std::string warframeCsv(const std::vector<WarframeRun>& runs) {
  std::string csv = "map,problem,solved,certified,time_s,optimal,raw,smoothed,straight,smoothing,solves,total_time_s\n";
  for (const auto& r : runs)
    csv += r.map + "," + std::to_string(r.problem) + "," + (r.solved ? "1" : "0") + "," + (r.certified ? "1" : "0") + "," +
           fmt(r.time_s, 6) + "," + fmt(r.optimal, 9) + "," + fmt(r.raw, 9) + "," + fmt(r.smoothed, 9) + "," +
           fmt(r.straight, 9) + "," + r.smoothing + "," + std::to_string(r.solves) + "," + fmt(r.total_time_s, 6) + "\n";
  return csv;
}

}  // namespace

int warframeMode(BenchRun& run) {
  const cli::Args& args = run.args;
  using cli::UsageError;
  if (args.has("map")) throw UsageError("--warframe and --map are separate modes: give one");
  WarframeInput wi;
  wi.dir = args.str("warframe");
  if (!std::filesystem::is_directory(wi.dir)) throw IoError("--warframe: '" + wi.dir + "' is not a directory");
  wi.problems = static_cast<std::size_t>(args.u64("problems", 50));
  if (wi.problems == 0) throw UsageError("--problems: must be >= 1");
  wi.safe_voxels = args.num("warframe-safe-dist", 0.9);
  if (!(wi.safe_voxels >= std::sqrt(3.0) / 2 && wi.safe_voxels < 1.0))
    throw UsageError("--warframe-safe-dist: '" + args.str("warframe-safe-dist") + "' must be in [0.867, 1)");
  wi.step_voxels = positiveFlag(args, "warframe-step", 4.0);
  wi.time_s = positiveFlag(args, "warframe-time", 1.0);
  wi.smoothing_passes = static_cast<int>(args.u64("warframe-passes", 15));
  wi.restarts = static_cast<int>(args.u64("warframe-restarts", 10));
  if (wi.restarts < 1 || wi.restarts > 100000)
    throw UsageError("--warframe-restarts: '" + args.str("warframe-restarts") + "' must be in [1, 100000]");
  if (wi.smoothing_passes < 1 || wi.smoothing_passes > 100)
    throw UsageError("--warframe-passes: '" + args.str("warframe-passes") + "' must be in [1, 100]");
  wi.seed = run.seed;
  wi.progress = !run.quiet;
  const auto runs = runWarframe(wi);
  Json jr = Json::array();
  for (const auto& r : runs) {
    Json j = Json::object();
    j.set("map", r.map).set("problem", r.problem).set("solved", r.solved).set("certified", r.certified);
    j.set("time_s", r.time_s).set("optimal", r.optimal).set("raw", r.raw).set("smoothed", r.smoothed);
    jr.push(j);
  }
  const std::string table = warframeTable(runs, wi.time_s);
  run.root.set("mode", "warframe").set("safe_distance_voxels", wi.safe_voxels).set("step_voxels", wi.step_voxels);
  run.root.set("budget_s", wi.time_s).set("runs", jr);
  run.outputs.add(cli::out::kWarframeCsv, warframeCsv(runs));
  return commitResults(run, cli::out::kWarframeMd, table);
}

}  // namespace torrt::bench
