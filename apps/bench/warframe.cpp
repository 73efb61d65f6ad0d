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
  bool solved = false, certified = false, voxel_checked = false;
  double time_s = kNaN, optimal = kNaN, raw = kNaN, smoothed = kNaN, straight = kNaN;
  double first = kNaN;     // path.csv length without --optimize-time (the smoothed first path)
  std::string smoothing;   // smoothing status (or its message when not ok)
  std::string algorithm;   // which trees grew (algorithmNote)
  std::size_t rounds = 0;  // anytime restarts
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
    if (tok.size() != 8 + o)
      throw IoError(path + ":" + std::to_string(line_no) + ": expected 8 numbers, got '" + line + "'");
    double v[8];
    for (int i = 0; i < 8; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(tok[o + static_cast<std::size_t>(i)].c_str(), &end);
      if (end == tok[o + static_cast<std::size_t>(i)].c_str() || *end != '\0' || !std::isfinite(v[i]))
        throw IoError(path + ":" + std::to_string(line_no) + ": '" + tok[o + static_cast<std::size_t>(i)] +
                      "' is not a number");
    }
    out.push_back({Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), v[6]});
  }
  if (out.empty()) throw IoError(path + ": no problems");
  return out;
}

/// Independent of the checker: the smallest distance from the polyline to any voxel centre, by
/// brute force over every voxel and every segment.
double voxelClearance(const std::vector<Vec3f>& voxels, const Path& path) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 a = path[i], d = path[i + 1] - path[i];
    const double dd = d.squaredNorm();
    for (const Vec3f& vf : voxels) {
      const Vec3 v = vf.cast<double>();
      const double t = dd > 0 ? std::clamp((v - a).dot(d) / dd, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * d - v).squaredNorm());
    }
  }
  return std::sqrt(best);
}

struct WarframeInput {
  std::string dir;
  std::size_t problems = 50;
  double safe_voxels = 0.9, time_s = 1, optimize_s = 1;
  std::optional<double> step_voxels;  // default: from the analysis, as torrt_plan
  RrtAlgorithm algorithm = RrtAlgorithm::Auto;
  std::uint64_t seed = 1;
  bool progress = true;
};

/// Every problem goes the way torrt_plan --map M --map-kind full3d --safe-dist S --max-time T
/// [--optimize-time O] takes it: loadMap, the file's declared grid as the C-space
/// (applyMapBounds), analyzeMap, the checker of the analysis, TargetRrt with the algorithm's
/// options, shortenAnytime, smoothPath with the default smoothing options; path.csv's polyline is
/// the smoother's waypoints.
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
    RawCloud info;
    MapPtr map = loadMap(mp, CleaningOptions{}, &info);
    AnalysisOptions ao;
    ao.map_kind = MapKind::Full3d;
    ao.safe_distance_m = in.safe_voxels;
    ao.step_size_m = in.step_voxels;
    applyMapBounds(ao, info, *map);
    const MapAnalysis an = analyzeMap(*map, ao);
    if (!an.ok) throw MapError(mp + ": unusable: " + an.failure);
    auto cc = makeKdTreeChecker(map, checkerOptions(an));
    std::vector<Vec3f> voxels = map->points();
    for (Vec3f& v : voxels) v = map->toFile(v.cast<double>()).cast<float>();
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
      const auto t0 = Clock::now();
      RrtOptions ro = withAlgorithm({}, in.algorithm);
      ro.step_size_m = an.step_size_m;
      ro.seed = in.seed + k;
      ro.max_time_s = in.time_s;
      const Vec3 s = map->toLocal(pr.start), g = map->toLocal(pr.goal);
      PlanResult res = TargetRrt(cc, ro).solve(s, g);
      r.time_s = since(t0);
      r.algorithm = algorithmNote(in.algorithm, ro, res);
      if (res.solved()) {
        r.raw = res.length_m;
        SmoothingOptions so;
        so.shortcut.seed = ro.seed;
        SmoothingResult sm = smoothPath(res.path, *cc, so);
        r.smoothing = toString(sm.status);
        r.solved = r.time_s <= in.time_s && !sm.trajectory.empty() && sm.certified;
        r.first = pathLength(sm.waypoints);
        if (in.optimize_s > 0) {
          AnytimeOptions opt;
          opt.time_s = in.optimize_s;
          const AnytimeResult ar = shortenAnytime(cc, ro, res, opt);
          r.rounds = ar.rounds;
          SmoothingResult sm2 = smoothPath(ar.path, *cc, so);
          // As torrt_plan: a shortened path the smoother cannot use falls back to the first path.
          if (!sm2.trajectory.empty())
            sm = std::move(sm2);
          else
            r.smoothing = toString(sm2.status) + " on the shortened path: first path kept";
        }
        Path wp = sm.waypoints;
        r.smoothed = pathLength(wp);
        r.certified = certifiedPath(*cc, wp);
        for (Vec3& p : wp) p = map->toFile(p);
        r.voxel_checked = wp.size() >= 2 && (wp.front() - pr.start).norm() < 1e-9 &&
                          (wp.back() - pr.goal).norm() < 1e-9 && voxelClearance(voxels, wp) >= in.safe_voxels - 1e-6;
        if (!r.voxel_checked) r.certified = false;
      } else {
        r.smoothing = toString(res.status);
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

std::string warframeTable(const std::vector<WarframeRun>& runs, double budget_s, bool optimized) {
  std::map<std::string, std::vector<const WarframeRun*>> by;
  for (const auto& r : runs) {
    by[r.map].push_back(&r);
    by["all"].push_back(&r);
  }
  std::string o =
      "| map | problems | solved within " + fmt(budget_s) +
      " s | time median / p90 [ms] | path.csv / optimum median (p90) | " +
      (optimized ? "path.csv / optimum after --optimize-time, median (p90) | " : "") +
      "certified + voxel-checked | raw / optimum median | straight line / optimum median |\n|---|---|---|---|---|" +
      (optimized ? "---|" : "") + "---|---|---|\n";
  for (const auto& [name, v] : by) {
    std::vector<double> t, first, ratio, raw, straight;
    std::size_t solved = 0, checked = 0;
    for (const auto* r : v) {
      straight.push_back(r->straight / r->optimal);
      if (!r->solved) continue;
      ++solved;
      checked += r->certified && r->voxel_checked;
      t.push_back(r->time_s * 1e3);
      first.push_back(r->first / r->optimal);
      ratio.push_back(r->smoothed / r->optimal);
      raw.push_back(r->raw / r->optimal);
    }
    char buf[768];
    const std::string opt_col =
        optimized ? fmt(interpolatedQuantile(ratio, 0.5), 4) + " (" + fmt(interpolatedQuantile(ratio, 0.9), 4) + ") | "
                  : "";
    std::snprintf(buf, sizeof buf, "| %s | %zu | %zu (%.1f %%) | %s / %s | %s (%s) | %s%zu / %zu | %s | %s |\n",
                  name.c_str(), v.size(), solved, 100.0 * double(solved) / double(v.size()),
                  fmt(interpolatedQuantile(t, 0.5), 3).c_str(), fmt(interpolatedQuantile(t, 0.9), 3).c_str(),
                  fmt(interpolatedQuantile(first, 0.5), 4).c_str(), fmt(interpolatedQuantile(first, 0.9), 4).c_str(),
                  opt_col.c_str(), checked, solved, fmt(interpolatedQuantile(raw, 0.5), 4).c_str(),
                  fmt(interpolatedQuantile(straight, 0.5), 4).c_str());
    o += buf;
  }
  return o;
}

std::string warframeCsv(const std::vector<WarframeRun>& runs) {
  std::string csv =
      "map,problem,solved,certified,time_s,optimal,raw,smoothed,straight,smoothing,first,voxel_checked,rounds,total_"
      "time_s,"
      "algorithm\n";
  for (const auto& r : runs)
    csv += r.map + "," + std::to_string(r.problem) + "," + (r.solved ? "1" : "0") + "," + (r.certified ? "1" : "0") +
           "," + fmt(r.time_s, 6) + "," + fmt(r.optimal, 9) + "," + fmt(r.raw, 9) + "," + fmt(r.smoothed, 9) + "," +
           fmt(r.straight, 9) + "," + r.smoothing + "," + fmt(r.first, 9) + "," + (r.voxel_checked ? "1" : "0") + "," +
           std::to_string(r.rounds) + "," + fmt(r.total_time_s, 6) + "," + r.algorithm + "\n";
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
  if (args.has("warframe-step")) wi.step_voxels = positiveFlag(args, "warframe-step", 1.0);
  wi.time_s = positiveFlag(args, "warframe-time", 1.0);
  wi.optimize_s = args.num("warframe-optimize", 1.0);
  if (!(wi.optimize_s >= 0.0 && wi.optimize_s <= 3600.0))
    throw UsageError("--warframe-optimize: '" + args.str("warframe-optimize") + "' must be in [0, 3600] s");
  wi.algorithm = parseRrtAlgorithm(args.str("warframe-algorithm", "auto"), "--warframe-algorithm");
  wi.seed = run.seed;
  wi.progress = !run.quiet;
  const auto runs = runWarframe(wi);
  Json jr = Json::array();
  for (const auto& r : runs) {
    Json j = Json::object();
    j.set("map", r.map).set("problem", r.problem).set("solved", r.solved).set("certified", r.certified);
    j.set("time_s", r.time_s)
        .set("optimal", r.optimal)
        .set("raw", r.raw)
        .set("first", r.first)
        .set("smoothed", r.smoothed);
    j.set("voxel_checked", r.voxel_checked).set("rounds", r.rounds).set("algorithm", r.algorithm);
    jr.push(j);
  }
  const std::string table = warframeTable(runs, wi.time_s, wi.optimize_s > 0);
  run.root.set("mode", "warframe").set("safe_distance_voxels", wi.safe_voxels);
  if (wi.step_voxels) run.root.set("step_voxels", *wi.step_voxels);
  run.root.set("algorithm", toString(wi.algorithm)).set("optimize_s", wi.optimize_s);
  run.root.set("budget_s", wi.time_s).set("runs", jr);
  run.outputs.add(cli::out::kWarframeCsv, warframeCsv(runs));
  return commitResults(run, cli::out::kWarframeMd, table);
}

}  // namespace torrt::bench
