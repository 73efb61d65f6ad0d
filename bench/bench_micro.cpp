// Micro-benchmarks: the kd-tree point query, the checker's certified clearance and
// segment check (kd-tree and OctoMap backends), one fixed-time min-snap solve and one simulator
// step (a 2 ms controller tick of the 13-state model integrated by CVODE).
//   build: cmake -DTORRT_BUILD_BENCHMARKS=ON ... && make bench_micro
//   run:   bench_micro            (AHN3 Delft from $TORRT_DATA_DIR or ../shared/maps, else the campus)
#include "torrt/collision/octomap_checker.hpp"
#include "torrt/dynamics/quadrotor.hpp"
#include "torrt/sim/integrator.hpp"
#include "torrt/smoothing/min_snap.hpp"
#include "torrt/torrt.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

using namespace torrt;

namespace {

struct World {
  MapPtr map;
  CheckerPtr low_checker;  // low altitude (ceiling ground + 14 m), S = 3 m, airborne
  Aabb low_box;
  std::string name;
};

const World& world() {
  static const World w = [] {
    World x;
    const char* env = std::getenv("TORRT_DATA_DIR");
    const std::string file =
        (std::filesystem::path(env ? env : TORRT_DATA_DIR_DEFAULT) / "ahn3_delft_merged.ply").string();
    if (std::filesystem::exists(file)) {
      x.map = loadMap(file);
      x.name = "ahn3_delft_merged";
    } else {
      x.map = PointCloudMap::fromPoints(generateCampus(), CleaningOptions{}, "campus");
      x.name = "campus";
    }
    x.low_box = x.map->bounds();
    x.low_box.max_m.z() = x.low_box.min_m.z() + 14.0;
    CheckerOptions o;
    o.safe_distance_m = 3.0;
    o.cspace = x.low_box;
    x.low_checker = makeKdTreeChecker(x.map, o);
    return x;
  }();
  return w;
}

std::vector<Vec3> randomPoints(const Aabb& box, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> v(n);
  for (auto& p : v) p = uniformIn(rng, box);
  return v;
}

/// Random segments of `length_m` inside the box, starting at certified-free points.
std::vector<std::pair<Vec3, Vec3>> freeSegments(const CollisionChecker& cc, double length_m, std::size_t n) {
  Rng rng(17);
  std::vector<std::pair<Vec3, Vec3>> v;
  const Aabb& box = cc.cspace();
  while (v.size() < n) {
    const Vec3 a = uniformIn(rng, box);
    const Vec3 b = a + length_m * normalVec(rng).cwiseProduct(Vec3(1, 1, 0.2)).normalized();
    if (box.contains(b) && cc.isFree(a)) v.emplace_back(a, b);
  }
  return v;
}

void BM_KdTreeNearest(benchmark::State& st) {
  const World& w = world();
  const auto pts = randomPoints(w.low_box, 4096, 1);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(w.map->nearestDistance(pts[i++ & 4095]));
  st.SetLabel(w.name);
}
BENCHMARK(BM_KdTreeNearest);

void BM_CertifiedClearance(benchmark::State& st) {
  const World& w = world();
  const auto pts = randomPoints(w.low_box, 4096, 2);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(w.low_checker->clearance(pts[i++ & 4095]));
  st.SetLabel(w.name + ", airborne, with the occupancy fast rejection");
}
BENCHMARK(BM_CertifiedClearance);

void BM_CertifiedSegment(benchmark::State& st) {
  const World& w = world();
  const auto segs = freeSegments(*w.low_checker, static_cast<double>(st.range(0)), 512);
  std::size_t i = 0, free_n = 0;
  std::uint64_t queries = 0;
  for (auto _ : st) {
    const auto& s = segs[i++ & 511];
    const SegmentCheck sc = w.low_checker->checkSegment(s.first, s.second);
    free_n += sc.free;
    queries += sc.queries;
  }
  st.counters["queries_per_check"] = double(queries) / double(st.iterations());
  st.counters["free_fraction"] = double(free_n) / double(st.iterations());
  st.SetLabel(w.name + " low altitude, m");
}
BENCHMARK(BM_CertifiedSegment)->Arg(5)->Arg(20)->Arg(50);

void BM_OctomapClearance(benchmark::State& st) {
  const World& w = world();
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.cspace = w.low_box;
  OctomapOptions oo;
  oo.resolution_m = static_cast<double>(st.range(0)) / 100.0;
  static std::map<long, std::shared_ptr<const OctomapChecker>> cache;
  auto& cc = cache[st.range(0)];
  if (!cc) cc = makeOctomapChecker(w.map, o, oo);
  const auto pts = randomPoints(w.low_box, 4096, 2);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(cc->clearance(pts[i++ & 4095]));
  st.SetLabel(w.name + ", resolution cm");
}
BENCHMARK(BM_OctomapClearance)->Arg(25)->Arg(50);

void BM_MinSnapFixedTime(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Rng rng(3);
  Path wp{Vec3::Zero()};
  std::vector<double> durations;
  for (int i = 1; i < n; ++i) {
    wp.push_back(wp.back() + uniformVec(rng, Vec3(4, -5, -2), Vec3(10, 5, 2)));
    durations.push_back(rng.uniform(1.5, 3.0));
  }
  for (auto _ : st) benchmark::DoNotOptimize(minSnapFixedTime(wp, durations));
  st.SetLabel("waypoints");
}
BENCHMARK(BM_MinSnapFixedTime)->Arg(10)->Arg(50);

void BM_SimulatorStep(benchmark::State& st) {
  // One 2 ms controller tick (500 Hz) of a hovering quadrotor with a slightly off hover thrust:
  // CVODE (Adams, defaults) integrates the 13-state equations of motion to the next tick.
  const QuadrotorParams params;
  Wrench w;
  w.thrust_N = params.hoverThrustN() * 1.01;
  w.moment_b_Nm = Vec3(1e-4, -1e-4, 0);
  OdeIntegrator ode(
      QuadState::kSize,
      [&](double, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
        const QuadState::Vector x = y;
        ydot = quadrotorDerivative(params, x, w);
        return true;
      },
      IntegratorOptions{});
  Eigen::VectorXd y = QuadState{}.toVector();
  ode.reset(0.0, y);
  double t = 0;
  long ticks = 0;
  for (auto _ : st) {
    if (++ticks % 5000 == 0) {  // every 10 s of flight: back to the start, so the state stays bounded
      st.PauseTiming();
      y = QuadState{}.toVector();
      t = 0;
      ode.reset(t, y);
      st.ResumeTiming();
    }
    t += 0.002;
    if (!ode.advance(t, y)) st.SkipWithError("CVODE failed");
  }
  st.counters["steps_per_tick"] = double(ode.steps()) / double(st.iterations());
}
BENCHMARK(BM_SimulatorStep);

}  // namespace

BENCHMARK_MAIN();
