// The min-snap smoother: chamfered corners, long segments split, Ceres time allocation, retiming,
// the uniform stretch onto the limits, certification and waypoint-insertion repairs.
#include "smoothing/curves.hpp"

#include "torrt/smoothing/min_snap.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace torrt::detail {

namespace {

// Rest-to-rest trapezoid time of one segment: the initial guess of the min-snap times.
double trapezoidTime(const Vec3& d, const KinematicLimits& limits) {
  const double len = d.norm();
  if (len <= 0.0) return 1e-3;
  const DirectionalLimits l = limits.along(d);
  const double v = l.speed_mps, a = l.accel_mps2;
  return len >= v * v / a ? len / v + v / a : 2.0 * std::sqrt(len / a);
}

// A curve that must pass *through* a sharp corner has to slow down there (a ~ v^2 kappa), whereas
// a B-spline cuts it. Each interior corner V (turn > 20 deg) is replaced by the two points
// V + d u_a and V + d u_b on its legs, d = min(cut_m, 0.35 x the shorter leg), when checkSegment
// certifies the chamfer between them; else V is kept. Legs are certified already, so the chamfered
// polyline is certified.
Path chamferCorners(const Path& w, const CollisionChecker& checker, double cut_m) {
  if (w.size() < 3 || !(cut_m > 0.0)) return w;
  Path out{w.front()};
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const Vec3 a = w[i - 1] - w[i], b = w[i + 1] - w[i];
    const double la = a.norm(), lb = b.norm();
    const double cos_turn = -a.dot(b) / (la * lb);  // 1 = straight on
    const double d = std::min(cut_m, 0.35 * std::min(la, lb));
    if (!(la > 0.0 && lb > 0.0) || cos_turn > std::cos(20.0 * kPi / 180.0) || !(d > 1e-6)) {
      out.push_back(w[i]);
      continue;
    }
    const Vec3 p1 = w[i] + a * (d / la), p2 = w[i] + b * (d / lb);
    if (checker.checkSegment(p1, p2).free) {
      out.push_back(p1);
      out.push_back(p2);
    } else {
      out.push_back(w[i]);
    }
  }
  out.push_back(w.back());
  return out;
}

// A degree-7 segment has a bell-shaped speed profile (peak 35/16 of the mean for a rest-to-rest
// one), so long straight segments are split with collinear waypoints to let the curve cruise
// (into pieces no longer than max_seg, at most kMaxSplits per segment: the gain is in the first few).
Path splitLongSegments(const Path& waypoints, double max_seg) {
  constexpr double kMaxSplits = 32.0;
  Path wp{waypoints.front()};
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Vec3 d = waypoints[i + 1] - waypoints[i];
    const int n = static_cast<int>(std::clamp(std::ceil(d.norm() / max_seg - 1e-9), 1.0, kMaxSplits));
    for (int k = 1; k <= n; ++k) wp.push_back(waypoints[i] + d * (static_cast<double>(k) / n));
  }
  return wp;
}

}  // namespace

CurveOutcome minSnapCurve(const Path& shortcut_path, const CollisionChecker& checker, const SmoothingOptions& opt,
                          SmoothingResult& res) {
  const KinematicLimits& limits = opt.limits;
  const MinSnapOptions& ms = opt.minsnap;
  CurveOutcome out;
  const double s = checker.safeDistance();
  const double cut = ms.corner_cut_m >= 0.0 ? ms.corner_cut_m : 2.0 * s;
  const Path waypoints = chamferCorners(shortcut_path, checker, cut);
  const double max_seg = ms.max_segment_m > 0.0
                             ? ms.max_segment_m
                             : std::max(s, 2.0 * limits.max_speed_mps * limits.max_speed_mps / limits.max_accel_mps2);
  Path wp = splitLongSegments(waypoints, max_seg);
  std::vector<double> t(wp.size() - 1);
  for (std::size_t i = 0; i + 1 < wp.size(); ++i) t[i] = trapezoidTime(wp[i + 1] - wp[i], limits);
  while (true) {
    if (ms.optimise_times && wp.size() > 2) {
      const TimeAllocation ta = allocateMinSnapTimes(wp, t, ms.max_time_iterations);
      res.solver_iterations += ta.iterations;
      res.solver_converged = res.solver_converged && ta.converged;
      t = ta.durations_s;
    }
    t = retimeToLimits([&](const std::vector<double>& d) { return minSnapFixedTime(wp, d); }, t, limits,
                       opt.retime_iterations);
    double alpha = 1.0;
    Trajectory traj = fitToLimits(minSnapFixedTime(wp, t), limits, &alpha);
    for (double& ti : t) ti *= alpha;
    CurveCertificate cert;
    if (settleCurve(std::move(traj), checker, opt.max_duration_s, "min-snap", "segment", out, &cert)) {
      out.waypoints = waypoints;  // the chamfered polyline (wp adds only points on its edges)
      return out;
    }
    if (res.repairs >= opt.repair.max_repairs) return out;
    // Repair: the curve cut a corner on segment i; pin it to the (certified) waypoint polyline at
    // the segment's midpoint and re-solve. Halving the time keeps the warm start consistent.
    const std::size_t i = cert.piece;
    const Vec3 mid = 0.5 * (wp[i] + wp[i + 1]);
    wp.insert(wp.begin() + static_cast<std::ptrdiff_t>(i) + 1, mid);
    const double half = 0.5 * t[i];
    t[i] = half;
    t.insert(t.begin() + static_cast<std::ptrdiff_t>(i) + 1, half);
    ++res.repairs;
  }
}

}  // namespace torrt::detail
