// Flight-simulation benchmarks: real-time factor of a 60 s flight at 500 Hz, tracking
// error versus speed in calm air, and arrival in 5 m/s wind with gusts. Results and the command
// line are recorded in docs/benchmarks.md ("Flight simulation").
//
// Counters: real_time_factor = simulated seconds per wall second; rms_err_m / max_err_m /
// final_err_m = position tracking errors of the (last) flight; steps_per_tick = CVODE steps per
// controller period.
#include "torrt/sim/simulator.hpp"
#include "torrt/smoothing/min_snap.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

namespace {

using namespace torrt;

/// Horizontal circle of radius r at speed v, with C2 quintic ramps of t_ramp at both ends.
FunctionTrajectory circle(double r_m, double v_mps, double duration_s, double t_ramp_s = 4.0) {
  const double w = v_mps / r_m, T = duration_s;
  const auto S = [](double s) { return 6 * std::pow(s, 5) - 15 * std::pow(s, 4) + 10 * std::pow(s, 3); };
  const auto Si = [](double s) { return std::pow(s, 6) - 3 * std::pow(s, 5) + 2.5 * std::pow(s, 4); };
  const auto Sd = [](double s) { return 30 * std::pow(s, 4) - 60 * std::pow(s, 3) + 30 * s * s; };
  return FunctionTrajectory(
      [=](double t) {
        double th, thd, thdd = 0.0;
        if (t < t_ramp_s) {
          const double s = t / t_ramp_s;
          th = w * t_ramp_s * Si(s), thd = w * S(s), thdd = w * Sd(s) / t_ramp_s;
        } else if (t > T - t_ramp_s) {
          const double s = (T - t) / t_ramp_s;
          th = w * (T - t_ramp_s) - w * t_ramp_s * Si(s), thd = w * S(s), thdd = -w * Sd(s) / t_ramp_s;
        } else {
          th = w * t_ramp_s * 0.5 + w * (t - t_ramp_s), thd = w;
        }
        FlatState st;
        st.p_w_m = Vec3(r_m * std::cos(th), r_m * std::sin(th), 20.0);
        st.v_w_mps = Vec3(-r_m * std::sin(th) * thd, r_m * std::cos(th) * thd, 0.0);
        st.a_w_mps2 = Vec3(-r_m * std::cos(th) * thd * thd - r_m * std::sin(th) * thdd,
                           -r_m * std::sin(th) * thd * thd + r_m * std::cos(th) * thdd, 0.0);
        st.yaw_rad = wrapAngle(th + kPi / 2);
        st.yaw_rate_radps = thd;
        return st;
      },
      0.0, duration_s);
}

/// A min-snap lap through a box of waypoints, time-scaled so its peak speed is `v_max_mps`.
PolynomialReference minSnapLap(double v_max_mps) {
  const Path wps{Vec3(0, 0, 20), Vec3(30, 5, 24), Vec3(45, 30, 22), Vec3(20, 45, 26), Vec3(-5, 30, 21), Vec3(0, 0, 20)};
  const Trajectory t = minSnapFixedTime(wps, {8, 8, 8, 8, 8});
  double v = 0.0;
  for (double s = 0.0; s <= t.duration(); s += 0.01) v = std::max(v, t.evaluate(s, 1).norm());
  return PolynomialReference(t.timeScaled(v / v_max_mps));
}

void report(benchmark::State& state, const SimResult& r, double sim_seconds) {
  state.counters["real_time_factor"] =
      benchmark::Counter(sim_seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rms_err_m"] = r.metrics.rms_position_error_m;
  state.counters["max_err_m"] = r.metrics.max_position_error_m;
  state.counters["final_err_m"] = r.metrics.final_position_error_m;
  state.counters["max_speed_mps"] = r.metrics.max_speed_mps;
  state.counters["steps_per_tick"] =
      static_cast<double>(r.integrator_steps) / static_cast<double>(std::max<std::uint64_t>(1, r.metrics.ticks));
  state.counters["ok"] = r.ok() ? 1.0 : 0.0;
}

/// 60 s flight (58 s circle at 5 m/s + 2 s settle) at 500 Hz; arg 0 = Adams, 1 = BDF.
void BM_Flight60sCircle5mps(benchmark::State& state) {
  const auto ref = circle(10.0, 5.0, 58.0);
  SimOptions o;
  o.integrator.method = state.range(0) == 0 ? IntegratorMethod::Adams : IntegratorMethod::Bdf;
  o.log_every_n_ticks = 5;
  SimResult r;
  for (auto _ : state) {
    r = simulateFlight(QuadrotorParams{}, ControllerOptions{}, ref, o);
    benchmark::DoNotOptimize(r.log.size());  // (an rvalue: the lvalue overload may clobber a double on GCC)
  }
  report(state, r, 60.0);
  state.SetLabel(toString(o.integrator.method));
}
BENCHMARK(BM_Flight60sCircle5mps)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Tracking error versus peak speed (calm air): min-snap lap, 500 Hz.
void BM_MinSnapLapTracking(benchmark::State& state) {
  const double v = static_cast<double>(state.range(0));
  const PolynomialReference ref = minSnapLap(v);
  SimOptions o;
  o.log_every_n_ticks = 5;
  SimResult r;
  for (auto _ : state) {
    r = simulateFlight(QuadrotorParams{}, ControllerOptions{}, ref, o);
    benchmark::DoNotOptimize(r.log.size());  // (an rvalue: the lvalue overload may clobber a double on GCC)
  }
  report(state, r, ref.endTime() + o.settle_time_s);
}
BENCHMARK(BM_MinSnapLapTracking)->DenseRange(1, 5, 1)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The verbatim paper controller (eqs. 8-11, small-angle eq. 9) on the same laps, for comparison.
void BM_MinSnapLapTrackingPaperController(benchmark::State& state) {
  const double v = static_cast<double>(state.range(0));
  const PolynomialReference ref = minSnapLap(v);
  SimOptions o;
  o.log_every_n_ticks = 5;
  ControllerOptions c;
  c.paper_exact = true;
  SimResult r;
  for (auto _ : state) {
    r = simulateFlight(QuadrotorParams{}, c, ref, o);
    benchmark::DoNotOptimize(r.log.size());  // (an rvalue: the lvalue overload may clobber a double on GCC)
  }
  report(state, r, ref.endTime() + o.settle_time_s);
}
BENCHMARK(BM_MinSnapLapTrackingPaperController)->Arg(1)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();

/// 5 m/s wind plus Dryden-like gusts (arg = gust intensity in m/s), over seeds 1..8: the worst
/// final error over the seeds is reported as final_err_m.
void BM_WindGustsArrival(benchmark::State& state) {
  const PolynomialReference ref = minSnapLap(5.0);
  SimResult worst;
  double worst_final = -1.0;
  for (auto _ : state) {
    worst_final = -1.0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      SimOptions o;
      o.log_every_n_ticks = 5;
      o.disturbances.wind_w_mps = Vec3(5.0, 0.0, 0.0);
      o.disturbances.gust_intensity_mps = static_cast<double>(state.range(0));
      o.disturbances.seed = seed;
      SimResult r = simulateFlight(QuadrotorParams{}, ControllerOptions{}, ref, o);
      if (!r.ok() || r.metrics.final_position_error_m > worst_final) {
        worst_final = r.ok() ? r.metrics.final_position_error_m : 1e9;
        worst = std::move(r);
      }
    }
  }
  report(state, worst, 8.0 * (ref.endTime() + 2.0));
}
BENCHMARK(BM_WindGustsArrival)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

/// Tracking in wind on the 5 m/s min-snap lap: args = (wind speed, gust intensity x 10,
/// controller: 0 default (disturbance observer), 1 PD only, 2 paper). The wind blows from 8
/// directions (45 deg apart), one gust seed each (seeds 1..8); rms_err_m is the worst RMS over the
/// 8 flights, mean_rms_err_m their mean, max_err_m the worst peak error.
void BM_WindTracking(benchmark::State& state) {
  const PolynomialReference ref = minSnapLap(5.0);
  const double wind = static_cast<double>(state.range(0));
  const double gust = static_cast<double>(state.range(1)) / 10.0;
  ControllerOptions c;
  if (state.range(2) == 1) c.observer_bandwidth_radps = 0.0;
  if (state.range(2) == 2) c.paper_exact = true;
  SimResult worst;
  double worst_rms = -1.0, sum_rms = 0.0, worst_peak = 0.0;
  for (auto _ : state) {
    worst_rms = -1.0, sum_rms = 0.0, worst_peak = 0.0;
    for (int i = 0; i < 8; ++i) {
      const double dir = i * kPi / 4.0;
      SimOptions o;
      o.log_every_n_ticks = 50;
      o.disturbances.wind_w_mps = Vec3(wind * std::cos(dir), wind * std::sin(dir), 0.0);
      o.disturbances.gust_intensity_mps = gust;
      o.disturbances.seed = static_cast<std::uint64_t>(i + 1);
      SimResult r = simulateFlight(QuadrotorParams{}, c, ref, o);
      const double rms = r.ok() ? r.metrics.rms_position_error_m : 1e9;
      sum_rms += rms;
      worst_peak = std::max(worst_peak, r.metrics.max_position_error_m);
      if (rms > worst_rms) worst_rms = rms, worst = std::move(r);
    }
  }
  report(state, worst, 8.0 * (ref.endTime() + 2.0));
  state.counters["mean_rms_err_m"] = sum_rms / 8.0;
  state.counters["max_err_m"] = worst_peak;
  state.SetLabel(state.range(2) == 0 ? "observer" : state.range(2) == 1 ? "pd" : "paper");
}
BENCHMARK(BM_WindTracking)
    ->Args({5, 15, 0})
    ->Args({8, 25, 0})
    ->Args({5, 15, 1})
    ->Args({8, 25, 1})
    ->Args({5, 15, 2})
    ->Args({8, 25, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_Derivative(benchmark::State& state) {
  const QuadrotorParams p;
  QuadState x;
  x.q_wb = quaternionFromEuler(Vec3(0.1, 0.2, 0.3));
  x.omega_b_radps = Vec3(0.1, 0.2, 0.3);
  const QuadState::Vector y = x.toVector();
  Wrench w;
  w.thrust_N = 10.0;
  for (auto _ : state) benchmark::DoNotOptimize(quadrotorDerivative(p, y, w));
}
BENCHMARK(BM_Derivative);

void BM_ControllerTick(benchmark::State& state) {
  const Controller c(QuadrotorParams{}, ControllerOptions{});
  QuadState x;
  x.q_wb = quaternionFromEuler(Vec3(0.1, 0.2, 0.3));
  FlatState r;
  r.p_w_m = Vec3(1, 2, 3);
  r.a_w_mps2 = Vec3(1, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(c.compute(x, r));
}
BENCHMARK(BM_ControllerTick);

}  // namespace

BENCHMARK_MAIN();
