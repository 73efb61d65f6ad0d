// The map-representation comparison: every certified backend (kd-tree, OctoMap, distance grid)
// and the plain nearest-point rule against a brute-force clearance, on the same random points
// and segments: build time, memory, query times, false free / false occupied rates.
#include "bench/modes.hpp"

#include "common/outputs.hpp"

#include "torrt/collision/distance_grid_checker.hpp"
#include "torrt/collision/octomap_checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>

namespace torrt::bench {
namespace {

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
    // One draw per statement (z, y, x), so the backend tables reproduce under every compiler.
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
    row.underestimate_median_m = interpolatedQuantile(under, 0.5);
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
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %s | %.2f %% (of %zu) | %.2f %% (of %zu) | %s |\n",
                  r.name.c_str(), fmt(r.build_s, 3).c_str(), fmt(r.memory_mb, 3).c_str(), fmt(r.point_us, 3).c_str(),
                  fmt(r.segment_us, 3).c_str(), 100 * r.false_free, r.exact_blocked, 100 * r.false_occupied,
                  r.exact_free, fmt(r.underestimate_median_m, 3).c_str());
    o += buf;
  }
  return o;
}

Json backendJson(const BackendRow& r) {
  Json j = Json::object();
  j.set("backend", r.name).set("build_s", r.build_s).set("memory_mb", r.memory_mb).set("point_query_us", r.point_us);
  j.set("segment_query_us", r.segment_us)
      .set("false_free_rate", r.false_free)
      .set("false_occupied_rate", r.false_occupied);
  j.set("exact_blocked_points", r.exact_blocked).set("exact_free_points", r.exact_free);
  j.set("underestimate_median_m", r.underestimate_median_m);
  return j;
}

}  // namespace

int backendsMode(BenchRun& run, const MapModeOptions& options, const BenchMap& map) {
  BackendInput bi;
  bi.map = map.map;
  bi.options = map.options;
  bi.map_load_s = map.load_s;
  bi.map_memory_mb = map.memory_mb;
  bi.resolutions = options.octree_resolutions;
  bi.grid_cells = options.grid_cells;
  bi.points = static_cast<std::size_t>(run.args.u64("backend-points", 1000));
  if (bi.points == 0) throw cli::UsageError("--backend-points: must be >= 1");
  bi.seed = run.seed;
  bi.progress = !run.quiet;
  const auto rows = compareBackends(bi);
  Json jr = Json::array();
  for (const auto& r : rows) jr.push(backendJson(r));
  run.root.set("mode", "compare-backends").set("backends", jr);
  const std::string table = backendTable(rows);
  return commitResults(run, cli::out::kBackendsMd, table);
}

}  // namespace torrt::bench
