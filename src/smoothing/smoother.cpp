#include "torrt/smoothing/smoother.hpp"

#include "torrt/core/error.hpp"
#include "torrt/smoothing/bspline.hpp"
#include "torrt/smoothing/min_snap.hpp"
#include "torrt/smoothing/shortcut.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <sstream>

namespace torrt {

std::string toString(SmootherKind kind) {
  switch (kind) {
    case SmootherKind::None: return "none";
    case SmootherKind::Shortcut: return "shortcut";
    case SmootherKind::BSpline: return "bspline";
    case SmootherKind::MinSnap: return "minsnap";
  }
  return "unknown";
}

SmootherKind parseSmootherKind(const std::string& text, const std::string& field) {
  if (text == "none") return SmootherKind::None;
  if (text == "shortcut") return SmootherKind::Shortcut;
  if (text == "bspline") return SmootherKind::BSpline;
  if (text == "minsnap") return SmootherKind::MinSnap;
  throw InvalidArgument(field + ": expected none|shortcut|bspline|minsnap, got '" + text + "'");
}

std::string toString(SmoothingStatus status) {
  switch (status) {
    case SmoothingStatus::Ok: return "ok";
    case SmoothingStatus::RepairFailed: return "repair_failed";
    case SmoothingStatus::LimitsUnreachable: return "limits_unreachable";
    case SmoothingStatus::InputUnsafe: return "input_unsafe";
  }
  return "unknown";
}

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || !(v > 0.0)) throw InvalidArgument(std::string(field) + ": must be > 0 and finite, got " + num(v));
}
void requireNonNegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) throw InvalidArgument(std::string(field) + ": must be >= 0 and finite, got " + num(v));
}

Path dropRepeats(const Path& path) {
  Path out;
  for (const Vec3& p : path)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

struct PolylineCertificate {
  bool free = true;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  Path refined;  ///< the same polyline, every edge certified by one plain checkSegment call
  std::string why;
};

// clearance() is a lower bound that may be more conservative at some points than at others, so a
// segment certified by one marching (e.g. the inflated shortcut check) can fail another's query
// points. A segment whose two halves are certified is certified too: a failing edge is bisected
// (up to 6 levels) and the midpoints become vertices of `refined`, so that every edge of the
// returned path passes a plain checkSegment (callers re-check it that way).
PolylineCertificate certifyPolyline(const Path& path, const CollisionChecker& checker) {
  PolylineCertificate c;
  if (path.empty()) return c;
  c.refined.push_back(path.front());
  if (path.size() == 1) {
    const PointCheck pc = checker.checkPoint(path.front());
    c.free = pc.free();
    c.min_clearance_m = pc.clearance_m;
    if (!c.free) c.why = "waypoint 0 is " + toString(pc.status);
    return c;
  }
  std::function<SegmentCheck(const Vec3&, const Vec3&, int)> check = [&](const Vec3& a, const Vec3& b, int depth) {
    SegmentCheck sc = checker.checkSegment(a, b);
    if (sc.free) {
      c.refined.push_back(b);
      return sc;
    }
    if (depth == 0 || sc.reason == PointStatus::OutOfRange) return sc;
    const Vec3 mid = 0.5 * (a + b);
    const SegmentCheck lo = check(a, mid, depth - 1);
    if (!lo.free) return lo;
    SegmentCheck hi = check(mid, b, depth - 1);
    hi.min_clearance_m = std::min(hi.min_clearance_m, lo.min_clearance_m);
    return hi;
  };
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const SegmentCheck sc = check(path[i], path[i + 1], 6);
    c.min_clearance_m = std::min(c.min_clearance_m, sc.min_clearance_m);
    if (!sc.free) {
      c.free = false;
      c.why = "segment " + std::to_string(i) + " (" + formatVec(path[i]) + " -> " + formatVec(path[i + 1]) + ") is " +
              toString(sc.reason) + " at " + formatVec(sc.blocked_at);
      return c;
    }
  }
  return c;
}

// Rest-to-rest trapezoid time of one segment: the initial guess of the min-snap times.
double trapezoidTime(const Vec3& d, const KinematicLimits& l) {
  const double len = d.norm();
  if (len <= 0.0) return 1e-3;
  const double uz = std::abs(d.z()) / len;
  double v = l.max_speed_mps, a = l.max_accel_mps2;
  if (l.max_vertical_speed_mps && uz > 0.0) v = std::min(v, *l.max_vertical_speed_mps / uz);
  if (l.max_vertical_accel_mps2 && uz > 0.0) a = std::min(a, *l.max_vertical_accel_mps2 / uz);
  return len >= v * v / a ? len / v + v / a : 2.0 * std::sqrt(len / a);
}

// Uniformly stretches time so the certified bounds meet the limits (exact for polynomials:
// velocity scales 1/alpha, acceleration 1/alpha^2). The tiny extra factor absorbs rounding.
Trajectory fitToLimits(const Trajectory& traj, const KinematicLimits& limits, double* alpha_out = nullptr) {
  const double alpha = limitStretch(trajectoryLimitBounds(traj), limits) * (1.0 + 1e-7);
  if (alpha_out) *alpha_out = alpha;
  if (!(alpha > 0.0) || !std::isfinite(alpha)) return traj;  // stationary curve: nothing to scale
  return traj.timeScaled(alpha);
}

void fillStats(SmoothingResult& r, const Trajectory& traj) {
  r.duration_s = traj.duration();
  r.trajectory_length_m = traj.arcLength();
  const LimitBounds b = trajectoryLimitBounds(traj);
  r.max_speed_mps = b.max_speed_mps;
  r.max_accel_mps2 = b.max_accel_mps2;
  r.max_vertical_speed_mps = b.max_vertical_speed_mps;
  r.max_vertical_accel_mps2 = b.max_vertical_accel_mps2;
}

// Snap-optimal time ratios ignore the limits: after the uniform stretch only the fastest segment
// touches a limit and the rest fly slower than allowed. A few damped local passes move every
// segment toward using its limits: T_i *= (r_i / r_max)^0.5 with r_i = the segment's own stretch factor
// (limitStretch of its certified bounds) relative to the global one. The final uniform stretch in
// fitToLimits still guarantees the limits; this only improves the duration.
// Damping of the retiming passes (measured on AHN3: 0.5 beats 0.7 and 0.3 overall).
constexpr double kRetimeExponent = 0.5;

void retimeToLimits(const Path& wp, std::vector<double>& t, const KinematicLimits& limits, int iterations) {
  const bool vertical = limits.max_vertical_speed_mps || limits.max_vertical_accel_mps2;
  // Duration after the uniform stretch is r_max * sum T; keep the best times seen, so retiming can
  // only shorten the flight (a pass can make things worse on badly conditioned time ratios).
  std::vector<double> best_t = t;
  double best_duration = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= iterations; ++it) {
    const Trajectory traj = minSnapFixedTime(wp, t);
    std::vector<double> r(t.size());
    double r_max = 0.0, sum_t = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      r[i] = limitStretch(pieceLimitBounds(traj.pieces()[i], 1e-2, vertical), limits);
      r_max = std::max(r_max, r[i]);
      sum_t += t[i];
    }
    if (!(r_max > 0.0) || !std::isfinite(r_max)) break;
    const double duration = r_max * sum_t;
    if (duration < best_duration) {
      best_duration = duration;
      best_t = t;
    }
    if (it == iterations) break;
    bool changed = false;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double f = std::pow(std::clamp(r[i] / r_max, 0.25, 1.0), kRetimeExponent);
      if (f < 0.98) changed = true;
      t[i] *= f;
    }
    if (!changed) break;
  }
  t = best_t;
}

// The B-spline in time with non-uniform knots: knot interval = span duration, so the curve stays
// C2 for any timing. Start uniform, then the same damped per-span passes as min-snap retiming
// (slow down where a limit binds, relative to the rest), keep the best stretched duration, and
// finally stretch uniformly to the limits.
Trajectory timedBSpline(const Path& q, const KinematicLimits& limits, int iterations) {
  const bool vertical = limits.max_vertical_speed_mps || limits.max_vertical_accel_mps2;
  const std::size_t spans = q.size() - 3;
  auto intervals = [&](const std::vector<double>& d) {
    // Knot intervals outside the domain [t_3, t_n] mirror the first / last span.
    std::vector<double> iv;
    iv.reserve(q.size() + 3);
    for (int k = 0; k < 3; ++k) iv.push_back(d.front());
    iv.insert(iv.end(), d.begin(), d.end());
    for (int k = 0; k < 3; ++k) iv.push_back(d.back());
    return iv;
  };
  std::vector<double> d(spans, 1.0), best_d = d;
  double best_duration = std::numeric_limits<double>::infinity();
  for (int it = 0; it <= iterations; ++it) {
    const Trajectory traj = cubicBSpline(q, intervals(d));
    std::vector<double> r(spans);
    double r_max = 0.0, sum = 0.0;
    for (std::size_t k = 0; k < spans; ++k) {
      r[k] = limitStretch(pieceLimitBounds(traj.pieces()[k], 1e-2, vertical), limits);
      r_max = std::max(r_max, r[k]);
      sum += d[k];
    }
    if (!(r_max > 0.0) || !std::isfinite(r_max)) break;
    if (r_max * sum < best_duration) {
      best_duration = r_max * sum;
      best_d = d;
    } else {
      break;
    }
    if (it == iterations) break;
    bool changed = false;
    for (std::size_t k = 0; k < spans; ++k) {
      const double f = std::pow(std::clamp(r[k] / r_max, 0.25, 1.0), kRetimeExponent);
      if (f < 0.98) changed = true;
      d[k] *= f;
    }
    if (!changed) break;
  }
  return fitToLimits(cubicBSpline(q, intervals(best_d)), limits);
}

struct CurveOutcome {
  bool certified = false;
  bool too_long = false;
  Trajectory trajectory;
  Path waypoints;
  double min_clearance_m = 0.0;
  std::string why;
};

// Min-snap with time allocation, limit stretch, certification and waypoint insertion (repair).
// Corner chamfering for min-snap: a curve that must pass *through* a sharp corner has to slow
// down there (a ~ v^2 kappa), whereas a B-spline cuts it. Each interior corner V (turn > 20 deg)
// is replaced by the two points V + d u_a and V + d u_b on its legs, d = min(cut_m, 0.35 x the
// shorter leg), when checkSegment certifies the chamfer between them; else V is kept. Legs are
// certified already, so the chamfered polyline is certified.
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

CurveOutcome minSnapLoop(const Path& shortcut_path, const CollisionChecker& checker, const SmoothingOptions& opt,
                         SmoothingResult& res) {
  const KinematicLimits limits = opt.limits();
  CurveOutcome out;
  const double cut = opt.minsnap_corner_cut_m >= 0.0 ? opt.minsnap_corner_cut_m : 2.0 * checker.safeDistance();
  const Path waypoints = chamferCorners(shortcut_path, checker, cut);
  // A degree-7 segment has a bell-shaped speed profile (peak 35/16 of the mean for a rest-to-rest
  // one), so long straight segments are split with collinear waypoints to let the curve cruise.
  // (Never below S, and at most kMaxSplits pieces per segment: the gain is in the first few.)
  constexpr double kMaxSplits = 32.0;
  const double max_seg = opt.minsnap_max_segment_m > 0.0
                             ? opt.minsnap_max_segment_m
                             : std::max(checker.safeDistance(),
                                        2.0 * limits.max_speed_mps * limits.max_speed_mps / limits.max_accel_mps2);
  Path wp{waypoints.front()};
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Vec3 d = waypoints[i + 1] - waypoints[i];
    const int n = static_cast<int>(std::clamp(std::ceil(d.norm() / max_seg - 1e-9), 1.0, kMaxSplits));
    for (int k = 1; k <= n; ++k) wp.push_back(waypoints[i] + d * (static_cast<double>(k) / n));
  }
  std::vector<double> t(wp.size() - 1);
  for (std::size_t i = 0; i + 1 < wp.size(); ++i) t[i] = trapezoidTime(wp[i + 1] - wp[i], limits);
  while (true) {
    if (opt.optimise_times && wp.size() > 2) {
      const TimeAllocation ta = allocateMinSnapTimes(wp, t, opt.max_time_iterations);
      res.solver_iterations += ta.iterations;
      res.solver_converged = res.solver_converged && ta.converged;
      t = ta.durations_s;
    }
    retimeToLimits(wp, t, limits, opt.retime_iterations);
    double alpha = 1.0;
    Trajectory traj = fitToLimits(minSnapFixedTime(wp, t), limits, &alpha);
    for (double& ti : t) ti *= alpha;
    if (traj.duration() > opt.max_duration_s) {
      out.too_long = true;
      out.why = "meeting the limits needs " + num(traj.duration()) + " s > max_duration_s " + num(opt.max_duration_s);
      return out;
    }
    const CurveCertificate cert = certifyTrajectory(traj, checker);
    if (cert.certified) {
      out.certified = true;
      out.trajectory = std::move(traj);
      out.waypoints = waypoints;  // the chamfered polyline (wp adds only points on its edges)
      out.min_clearance_m = cert.min_clearance_m;
      return out;
    }
    out.why = "min-snap not certified: " + toString(cert.reason) + " at t=" + num(cert.t_blocked_s) + " s (" +
              formatVec(cert.blocked_at) + "), segment " + std::to_string(cert.piece);
    if (res.repairs >= opt.max_repairs) return out;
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

// Cubic B-spline on the densified waypoint polyline, repaired by raising the multiplicity of the
// offending corner's control point (multiplicity 3 puts the curve on the polyline there), else by
// refining the control points of the offending span.
CurveOutcome bsplineLoop(const Path& waypoints, const CollisionChecker& checker, const SmoothingOptions& opt,
                         SmoothingResult& res) {
  const KinematicLimits limits = opt.limits();
  CurveOutcome out;
  out.waypoints = waypoints;
  struct Ctrl {
    Vec3 p;
    int multiplicity;
    bool corner;
  };
  const double h = opt.bspline_spacing_m > 0.0 ? opt.bspline_spacing_m : checker.safeDistance();
  std::vector<Ctrl> ctrl;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Vec3 d = waypoints[i + 1] - waypoints[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / h - 1e-9)));
    ctrl.push_back({waypoints[i], i == 0 ? 3 : 1, i > 0});
    for (int k = 1; k < n; ++k) ctrl.push_back({waypoints[i] + d * (static_cast<double>(k) / n), 1, false});
  }
  ctrl.push_back({waypoints.back(), 3, false});
  while (true) {
    Path q;
    std::vector<std::size_t> base;  // expanded index -> ctrl index
    for (std::size_t i = 0; i < ctrl.size(); ++i)
      for (int m = 0; m < ctrl[i].multiplicity; ++m) {
        q.push_back(ctrl[i].p);
        base.push_back(i);
      }
    Trajectory traj = timedBSpline(q, limits, opt.retime_iterations);
    if (traj.duration() > opt.max_duration_s) {
      out.too_long = true;
      out.why = "meeting the limits needs " + num(traj.duration()) + " s > max_duration_s " + num(opt.max_duration_s);
      return out;
    }
    const CurveCertificate cert = certifyTrajectory(traj, checker);
    if (cert.certified) {
      out.certified = true;
      out.trajectory = std::move(traj);
      out.min_clearance_m = cert.min_clearance_m;
      return out;
    }
    out.why = "B-spline not certified: " + toString(cert.reason) + " at t=" + num(cert.t_blocked_s) + " s (" +
              formatVec(cert.blocked_at) + "), span " + std::to_string(cert.piece);
    if (res.repairs >= opt.max_repairs) return out;
    const std::size_t lo = base[cert.piece], hi = base[std::min(cert.piece + 3, base.size() - 1)];
    std::size_t pick = ctrl.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = lo; i <= hi; ++i)
      if (ctrl[i].corner && ctrl[i].multiplicity < 3) {
        const double dist = (ctrl[i].p - cert.blocked_at).norm();
        if (dist < best) {
          best = dist;
          pick = i;
        }
      }
    if (pick < ctrl.size()) {
      ++ctrl[pick].multiplicity;
    } else {
      // No corner left to tighten: halve the control spacing over the span.
      std::vector<Ctrl> refined(ctrl.begin(), ctrl.begin() + static_cast<std::ptrdiff_t>(lo) + 1);
      for (std::size_t i = lo + 1; i < ctrl.size(); ++i) {
        if (i <= hi) refined.push_back({0.5 * (ctrl[i - 1].p + ctrl[i].p), 1, false});
        refined.push_back(ctrl[i]);
      }
      ctrl = std::move(refined);
    }
    ++res.repairs;
  }
}

}  // namespace

KinematicLimits SmoothingOptions::limits() const {
  KinematicLimits l;
  l.max_speed_mps = max_speed_mps;
  l.max_accel_mps2 = max_accel_mps2;
  l.max_vertical_speed_mps = max_vertical_speed_mps;
  l.max_vertical_accel_mps2 = max_vertical_accel_mps2;
  return l;
}

void SmoothingOptions::validate() const {
  requirePositive(max_speed_mps, "max_speed_mps");
  requirePositive(max_accel_mps2, "max_accel_mps2");
  if (max_vertical_speed_mps) requirePositive(*max_vertical_speed_mps, "max_vertical_speed_mps");
  if (max_vertical_accel_mps2) requirePositive(*max_vertical_accel_mps2, "max_vertical_accel_mps2");
  requirePositive(sample_rate_hz, "sample_rate_hz");
  if (sample_rate_hz > 10000.0)
    throw InvalidArgument("sample_rate_hz: must be <= 10000, got " + num(sample_rate_hz));
  if (!std::isfinite(fixed_yaw_rad)) throw InvalidArgument("fixed_yaw_rad: must be finite, got " + num(fixed_yaw_rad));
  if (max_repairs < 0) throw InvalidArgument("max_repairs: must be >= 0, got " + std::to_string(max_repairs));
  requireNonNegative(densify_spacing_m, "densify_spacing_m");
  if (!std::isfinite(shortcut_margin_m))
    throw InvalidArgument("shortcut_margin_m: must be finite, got " + num(shortcut_margin_m));
  if (shortcut_iterations < 0)
    throw InvalidArgument("shortcut_iterations: must be >= 0, got " + std::to_string(shortcut_iterations));
  if (shortcut_passes < 1 || shortcut_passes > 100)
    throw InvalidArgument("shortcut_passes: must be in [1, 100], got " + std::to_string(shortcut_passes));
  requireNonNegative(bspline_spacing_m, "bspline_spacing_m");
  if (max_time_iterations < 0)
    throw InvalidArgument("max_time_iterations: must be >= 0, got " + std::to_string(max_time_iterations));
  requireNonNegative(minsnap_max_segment_m, "minsnap_max_segment_m");
  if (!std::isfinite(minsnap_corner_cut_m))
    throw InvalidArgument("minsnap_corner_cut_m: must be finite, got " + num(minsnap_corner_cut_m));
  if (retime_iterations < 0)
    throw InvalidArgument("retime_iterations: must be >= 0, got " + std::to_string(retime_iterations));
  requirePositive(max_duration_s, "max_duration_s");
}

SmoothingResult smoothPath(const Path& rrt_path, const CollisionChecker& checker, const SmoothingOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  opt.validate();
  if (rrt_path.size() < 2)
    throw InvalidArgument("rrt_path: needs >= 2 waypoints, got " + std::to_string(rrt_path.size()));
  for (std::size_t i = 0; i < rrt_path.size(); ++i)
    if (!rrt_path[i].allFinite()) throw InvalidArgument("rrt_path[" + std::to_string(i) + "]: not finite");
  const std::uint64_t q0 = checker.counters().clearance_queries;
  SmoothingResult res;
  res.kind = opt.kind;
  res.seed = opt.seed;
  res.length_before_m = pathLength(rrt_path);
  auto finish = [&](SmoothingResult& r) {
    r.clearance_queries = checker.counters().clearance_queries - q0;
    r.trajectory.setYaw(opt.yaw_mode, opt.fixed_yaw_rad);
    r.smoothing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  const Path input = dropRepeats(rrt_path);
  const PolylineCertificate input_cert = certifyPolyline(input, checker);
  if (!input_cert.free) {
    res.status = SmoothingStatus::InputUnsafe;
    res.waypoints = input;
    res.length_after_m = pathLength(input);
    res.message = "input path not certified free: " + input_cert.why;
    return finish(res);
  }

  Path waypoints = input_cert.refined;
  if (opt.kind != SmootherKind::None && input.size() >= 2) {
    ShortcutOptions so;
    so.densify_spacing_m = opt.densify_spacing_m;
    // The margin leaves a curve room near the shortcuts; a polyline is flown as it is.
    const bool polyline = opt.kind == SmootherKind::Shortcut;
    so.margin_m = opt.shortcut_margin_m >= 0.0 ? opt.shortcut_margin_m : (polyline ? 0.0 : -1.0);
    so.random_iterations = opt.shortcut_iterations;
    waypoints = input;
    for (int pass = 0; pass < opt.shortcut_passes; ++pass) {
      so.seed = opt.seed + static_cast<std::uint64_t>(pass);
      const ShortcutResult sr = shortcutPath(waypoints, checker, so);
      waypoints = sr.path;
      res.greedy_shortcuts += sr.greedy_shortcuts;
      res.random_shortcuts += sr.random_shortcuts;
      if (!(sr.length_after_m < sr.length_before_m * (1.0 - 1e-3))) break;
    }
  }
  PolylineCertificate wp_cert = certifyPolyline(waypoints, checker);
  if (!wp_cert.free) {
    // Every shortcut was certified with S + margin, but the base checker's (different) query
    // points may still fail to certify one: keep the certified input path instead.
    wp_cert = input_cert;
    res.greedy_shortcuts = res.random_shortcuts = 0;
  }
  waypoints = wp_cert.refined;
  res.waypoints = waypoints;
  res.length_after_m = pathLength(waypoints);

  const KinematicLimits limits = opt.limits();
  // Any trajectory along the path needs at least length / vmax: reject hopeless limits up front.
  if (res.length_after_m / opt.max_speed_mps > opt.max_duration_s) {
    res.status = SmoothingStatus::LimitsUnreachable;
    res.message = "meeting the limits needs >= " + num(res.length_after_m / opt.max_speed_mps) +
                  " s > max_duration_s " + num(opt.max_duration_s);
    return finish(res);
  }
  auto usePolyline = [&](const Path& wp, double min_clearance) {
    res.trajectory = polylineTrajectory(wp, limits);
    res.certified = true;
    res.min_clearance_m = min_clearance;
    fillStats(res, res.trajectory);
  };
  auto tooLong = [&](const std::string& why) {
    res.status = SmoothingStatus::LimitsUnreachable;
    res.trajectory = Trajectory();
    res.certified = false;
    res.message = why;
  };

  if (waypoints.size() < 2 || res.length_after_m <= 0.0) {
    res.status = SmoothingStatus::Ok;
    res.certified = true;
    res.min_clearance_m = wp_cert.min_clearance_m;
    res.message = "start equals goal: empty trajectory";
    return finish(res);
  }

  if (opt.kind == SmootherKind::None || opt.kind == SmootherKind::Shortcut) {
    usePolyline(waypoints, wp_cert.min_clearance_m);
    if (res.duration_s > opt.max_duration_s) {
      tooLong("meeting the limits needs " + num(res.duration_s) + " s > max_duration_s " + num(opt.max_duration_s));
      return finish(res);
    }
    res.status = SmoothingStatus::Ok;
    res.message = opt.kind == SmootherKind::None ? "polyline trajectory on the input path"
                                                 : "polyline trajectory on the shortcut path";
    return finish(res);
  }

  const CurveOutcome co = opt.kind == SmootherKind::MinSnap ? minSnapLoop(waypoints, checker, opt, res)
                                                            : bsplineLoop(waypoints, checker, opt, res);
  if (co.too_long) {
    tooLong(co.why);
    return finish(res);
  }
  if (co.certified) {
    res.status = SmoothingStatus::Ok;
    res.trajectory = co.trajectory;
    // Min-snap: report the chamfered polyline it flies through (its repair points and splits
    // lie on its edges), refined so every edge passes a plain checkSegment (path.csv, callers'
    // re-checks); in the unlikely case that fails, keep the certified shortcut polyline.
    if (opt.kind == SmootherKind::MinSnap && co.waypoints.size() >= 2) {
      const PolylineCertificate cc = certifyPolyline(co.waypoints, checker);
      if (cc.free) {
        res.waypoints = cc.refined;
        res.length_after_m = pathLength(res.waypoints);
      }
    }
    res.certified = true;
    res.min_clearance_m = co.min_clearance_m;
    fillStats(res, res.trajectory);
    res.message = toString(opt.kind) + " trajectory certified with " + std::to_string(res.repairs) + " repair(s)";
    return finish(res);
  }
  // Repair budget exhausted: return the certified polyline instead, never the uncertified curve.
  usePolyline(waypoints, wp_cert.min_clearance_m);
  res.status = SmoothingStatus::RepairFailed;
  res.fallback_used = true;
  res.message = co.why + "; gave up after " + std::to_string(res.repairs) + " repair(s), returned the polyline fallback";
  if (res.duration_s > opt.max_duration_s)
    tooLong("meeting the limits needs " + num(res.duration_s) + " s > max_duration_s " + num(opt.max_duration_s));
  return finish(res);
}

Json toJson(const SmoothingOptions& o) {
  Json j = Json::object();
  j.set("smoother", toString(o.kind));
  j.set("max_speed_mps", o.max_speed_mps);
  j.set("max_accel_mps2", o.max_accel_mps2);
  j.set("max_vertical_speed_mps", o.max_vertical_speed_mps ? Json(*o.max_vertical_speed_mps) : Json());
  j.set("max_vertical_accel_mps2", o.max_vertical_accel_mps2 ? Json(*o.max_vertical_accel_mps2) : Json());
  j.set("sample_rate_hz", o.sample_rate_hz);
  j.set("yaw_mode", toString(o.yaw_mode));
  j.set("fixed_yaw_rad", o.fixed_yaw_rad);
  j.set("seed", o.seed);
  j.set("max_repairs", o.max_repairs);
  j.set("densify_spacing_m", o.densify_spacing_m);
  j.set("shortcut_margin_m", o.shortcut_margin_m);
  j.set("shortcut_passes", o.shortcut_passes);
  j.set("shortcut_iterations", o.shortcut_iterations);
  j.set("bspline_spacing_m", o.bspline_spacing_m);
  j.set("optimise_times", o.optimise_times);
  j.set("max_time_iterations", o.max_time_iterations);
  j.set("minsnap_max_segment_m", o.minsnap_max_segment_m);
  j.set("minsnap_corner_cut_m", o.minsnap_corner_cut_m);
  j.set("retime_iterations", o.retime_iterations);
  j.set("max_duration_s", o.max_duration_s);
  return j;
}

Json toJson(const SmoothingResult& r) {
  Json j = Json::object();
  j.set("status", toString(r.status));
  j.set("message", r.message);
  j.set("smoother", toString(r.kind));
  j.set("certified", r.certified);
  j.set("fallback_used", r.fallback_used);
  j.set("waypoints", r.waypoints.size());
  j.set("length_before_m", r.length_before_m);
  j.set("length_after_m", r.length_after_m);
  j.set("duration_s", r.duration_s);
  j.set("trajectory_length_m", r.trajectory_length_m);
  j.set("max_speed_mps", r.max_speed_mps);
  j.set("max_accel_mps2", r.max_accel_mps2);
  j.set("max_vertical_speed_mps", r.max_vertical_speed_mps);
  j.set("max_vertical_accel_mps2", r.max_vertical_accel_mps2);
  j.set("min_clearance_m", r.min_clearance_m);
  Json solver = Json::object();
  solver.set("iterations", r.solver_iterations);
  solver.set("converged", r.solver_converged);
  solver.set("repairs", r.repairs);
  j.set("solver", solver);
  Json sc = Json::object();
  sc.set("greedy", r.greedy_shortcuts);
  sc.set("random", r.random_shortcuts);
  j.set("shortcuts", sc);
  j.set("clearance_queries", r.clearance_queries);
  j.set("smoothing_time_s", r.smoothing_time_s);
  j.set("seed", r.seed);
  return j;
}

}  // namespace torrt
