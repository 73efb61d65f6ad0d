// Min-snap and smoothing benchmarks. Google Benchmark; numbers in docs/benchmarks.md.
//   build: cmake -DTORRT_BUILD_BENCHMARKS=ON ... && cmake --build . --target bench_minsnap
//   run:   bench/bench_minsnap [--benchmark_filter=...]   (real maps: $TORRT_DATA_DIR or ../shared/maps)
//   TORRT_BENCH_NO_ALLOC=1 runs the AHN3 rows without the Ceres time allocation (for comparison).
//
// s_per_segment is the CPU time of one call divided by the number of segments (SI prefix).
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/planner/grid_search.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/smoothing/min_snap.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>

using namespace torrt;

namespace {

// A random walk of waypoints with 4..10 m legs, like a shortcut RRT path.
Path randomWaypoints(int n, std::uint64_t seed) {
  Rng rng(seed);
  Path w;
  Vec3 p(0, 0, 20);
  for (int i = 0; i < n; ++i) {
    w.push_back(p);
    const double yaw = rng.uniform(-kPi, kPi);
    const double len = rng.uniform(4.0, 10.0);
    p += Vec3(len * std::cos(yaw), len * std::sin(yaw), rng.uniform(-1.0, 1.0));
  }
  return w;
}

std::vector<double> trapezoidTimes(const Path& w) {
  std::vector<double> t;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) t.push_back(std::max(0.5, (w[i + 1] - w[i]).norm() / 5.0 + 5.0 / 3.0));
  return t;
}

void setPerSegment(benchmark::State& state, int segments) {
  // Printed with an SI prefix: "271n" = 271 ns per segment.
  state.counters["s_per_segment"] = benchmark::Counter(
      static_cast<double>(segments), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["segments"] = segments;
}

// Fixed-time inner problem: block-tridiagonal solve + coefficients.
void BM_MinSnapFixedTime(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Path w = randomWaypoints(n, 1);
  const std::vector<double> t = trapezoidTimes(w);
  for (auto _ : state) benchmark::DoNotOptimize(minSnapFixedTime(w, t));
  setPerSegment(state, n - 1);
}
BENCHMARK(BM_MinSnapFixedTime)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

// Cost and its analytic gradient (what each L-BFGS evaluation costs).
void BM_MinSnapCostGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Path w = randomWaypoints(n, 1);
  const std::vector<double> t = trapezoidTimes(w);
  std::vector<double> g;
  for (auto _ : state) benchmark::DoNotOptimize(minSnapCostAndGradient(w, t, &g));
  setPerSegment(state, n - 1);
}
BENCHMARK(BM_MinSnapCostGradient)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

// Time allocation (Ceres L-BFGS on log-times, <= 50 iterations) followed by the fixed-time solve.
void BM_MinSnapWithTimeAllocation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Path w = randomWaypoints(n, 1);
  const std::vector<double> t0 = trapezoidTimes(w);
  int iterations = 0;
  for (auto _ : state) {
    const TimeAllocation ta = allocateMinSnapTimes(w, t0, 50);
    iterations = ta.iterations;
    benchmark::DoNotOptimize(minSnapFixedTime(w, ta.durations_s));
  }
  setPerSegment(state, n - 1);
  state.counters["lbfgs_iterations"] = iterations;
}
BENCHMARK(BM_MinSnapWithTimeAllocation)->Arg(5)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);

// Analytic obstacle models (free space with a floor at z = 0) so that the pipeline numbers measure
// the smoother, not the map: time allocation + retiming + limit stretch + certification (+ repairs).
class OpenSpace final : public DistanceBackend {
 public:
  double distanceBound(const Vec3& p, double) const override { return std::max(0.0, p.z()); }
  std::size_t memoryBytes() const override { return 0; }
  std::string name() const override { return "open space"; }
};

// Balls inside every corner of a forward zig-zag, S + 0.6 m from both legs: the polyline is free
// but a smooth curve through the corner cuts into the shell, so the repair loop has work to do.
class CornerBalls final : public DistanceBackend {
 public:
  explicit CornerBalls(const Path& w) {
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      const Vec3 a = (w[i - 1] - w[i]).normalized(), b = (w[i + 1] - w[i]).normalized();
      const Vec3 bis = (a + b).normalized();
      const double half = 0.5 * std::acos(std::clamp(a.dot(b), -1.0, 1.0));
      if (!bis.allFinite() || std::sin(half) < 0.2) continue;
      centers_.push_back(w[i] + bis * ((3.0 + 0.6 + kRadius) / std::sin(half)));
    }
  }
  double distanceBound(const Vec3& p, double) const override {
    double d = std::max(0.0, p.z());
    for (const Vec3& c : centers_) d = std::min(d, std::max(0.0, (p - c).norm() - kRadius));
    return d;
  }
  std::size_t memoryBytes() const override { return 0; }
  std::string name() const override { return "corner balls"; }

 private:
  static constexpr double kRadius = 0.5;
  std::vector<Vec3> centers_;
};

/// A full3d checker with S = 3 m over a 20 km box around the origin.
CollisionChecker analyticChecker(std::shared_ptr<const DistanceBackend> backend) {
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.map_kind = MapKind::Full3d;
  o.cspace = Aabb(Vec3::Constant(-1e4), Vec3::Constant(1e4));
  return CollisionChecker(std::move(backend), o);
}

Path zigZag(int n, std::uint64_t seed) {
  Rng rng(seed);
  Path w;
  Vec3 p(0, 0, 20);
  for (int i = 0; i < n; ++i) {
    w.push_back(p);
    const double yaw = (i % 2 ? 1.0 : -1.0) * rng.uniform(0.5, 1.0);
    const double len = rng.uniform(12.0, 20.0);
    p += Vec3(len * std::cos(yaw), len * std::sin(yaw), rng.uniform(-1.0, 1.0));
  }
  return w;
}

void BM_MinSnapPipelineWithRepairs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool allocate = state.range(1) != 0;
  const Path w = zigZag(n, 2);
  const CollisionChecker checker = analyticChecker(std::make_shared<const CornerBalls>(w));
  SmoothingOptions opt;
  opt.kind = SmootherKind::MinSnap;
  opt.minsnap.optimise_times = allocate;
  opt.shortcut.random_iterations = 0;
  opt.shortcut.margin_m = 1e6;  // keep all n waypoints
  SmoothingResult last;
  for (auto _ : state) {
    last = smoothPath(w, checker, opt);
    benchmark::DoNotOptimize(last);
  }
  state.SetLabel(toString(last.status));
  setPerSegment(state, static_cast<int>(last.trajectory.pieceCount()));
  state.counters["repairs"] = last.repairs;
}
BENCHMARK(BM_MinSnapPipelineWithRepairs)
    ->ArgsProduct({{5, 10, 20, 50, 100}, {0, 1}})
    ->ArgNames({"waypoints", "allocate"})
    ->Unit(benchmark::kMillisecond);

void BM_MinSnapPipelineOpenSpace(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool allocate = state.range(1) != 0;
  const Path w = randomWaypoints(n, 1);
  const CollisionChecker checker = analyticChecker(std::make_shared<const OpenSpace>());
  SmoothingOptions opt;
  opt.kind = SmootherKind::MinSnap;
  opt.minsnap.optimise_times = allocate;
  opt.shortcut.random_iterations = 0;
  opt.shortcut.margin_m = 1e6;  // no shortcut is ever accepted: keep all n waypoints
  int segments = 0, repairs = 0;
  for (auto _ : state) {
    const SmoothingResult r = smoothPath(w, checker, opt);
    segments = static_cast<int>(r.trajectory.pieceCount());
    repairs = r.repairs;
    benchmark::DoNotOptimize(r);
  }
  setPerSegment(state, segments);
  state.counters["repairs"] = repairs;
}
BENCHMARK(BM_MinSnapPipelineOpenSpace)
    ->ArgsProduct({{5, 10, 20, 50, 100}, {0, 1}})
    ->ArgNames({"waypoints", "allocate"})
    ->Unit(benchmark::kMillisecond);

// The whole smoothPath on real AHN3 Delft RRT paths at low altitude (ceiling ground + 14 m).
struct Ahn3Fixture {
  MapPtr map;
  CheckerPtr checker;
  std::vector<Path> paths;
  bool ok = false;
};

const Ahn3Fixture& ahn3() {
  static const Ahn3Fixture fx = [] {
    Ahn3Fixture f;
    const char* env = std::getenv("TORRT_DATA_DIR");
    const std::string dir = env ? env : TORRT_DATA_DIR_DEFAULT;
    const std::string file = (std::filesystem::path(dir) / "ahn3_delft_merged.ply").string();
    if (!std::filesystem::exists(file)) return f;
    f.map = loadMap(file);
    AnalysisOptions ao;
    ao.safe_distance_m = 3.0;
    ao.step_size_m = 5.0;
    const MapAnalysis an = analyzeMap(*f.map, ao);
    CheckerOptions co;
    co.safe_distance_m = 3.0;
    co.cspace = an.cspace;
    co.cspace.max_m.z() = f.map->bounds().min_m.z() + 14.0;
    f.checker = makeKdTreeChecker(f.map, co);
    for (const auto& q : feasibleQueries(*f.checker, 6, 100.0, 2.5, 42)) {
      RrtOptions ro;
      ro.step_size_m = 5.0;
      ro.seed = 1;
      TargetRrt rrt(f.checker, ro);
      const PlanResult r = rrt.solve(q.start, q.goal);
      if (r.solved()) f.paths.push_back(r.path);
    }
    f.ok = !f.paths.empty();
    return f;
  }();
  return fx;
}

void BM_SmoothPathAhn3(benchmark::State& state) {
  const Ahn3Fixture& fx = ahn3();
  if (!fx.ok) {
    state.SkipWithError("ahn3_delft_merged.ply not found (set TORRT_DATA_DIR)");
    return;
  }
  const auto kind = static_cast<SmootherKind>(state.range(0));
  const std::size_t which = static_cast<std::size_t>(state.range(1)) % fx.paths.size();
  SmoothingOptions opt;
  opt.kind = kind;
  if (std::getenv("TORRT_BENCH_NO_ALLOC")) opt.minsnap.optimise_times = false;
  SmoothingResult last;
  for (auto _ : state) {
    last = smoothPath(fx.paths[which], *fx.checker, opt);
    benchmark::DoNotOptimize(last);
  }
  state.SetLabel(toString(kind) + " " + toString(last.status));
  state.counters["rrt_wp"] = static_cast<double>(fx.paths[which].size());
  state.counters["out_wp"] = static_cast<double>(last.waypoints.size());
  state.counters["repairs"] = last.repairs;
  state.counters["duration_s"] = last.duration_s;
  state.counters["queries"] = static_cast<double>(last.clearance_queries);
}
BENCHMARK(BM_SmoothPathAhn3)
    ->ArgsProduct({{static_cast<int>(SmootherKind::Shortcut), static_cast<int>(SmootherKind::BSpline),
                    static_cast<int>(SmootherKind::MinSnap)},
                   {0, 1, 2, 3, 4, 5}})
    ->ArgNames({"kind", "path"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
