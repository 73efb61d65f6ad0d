// The smoothing pipeline: certify the input, shortcut it, then hand the polyline to the smoother of
// the requested kind; a curve that cannot be certified falls back to the certified polyline.
#include "torrt/smoothing/smoother.hpp"

#include "smoothing/curves.hpp"
#include "smoothing/polyline_certificate.hpp"
#include "torrt/core/error.hpp"
#include "torrt/smoothing/polyline.hpp"
#include "torrt/smoothing/shortcut.hpp"

#include <chrono>
#include <cmath>

namespace torrt {

using detail::num;
using detail::tooLongWhy;

std::string toString(SmootherKind kind) {
  switch (kind) {
    case SmootherKind::None:
      return "none";
    case SmootherKind::Shortcut:
      return "shortcut";
    case SmootherKind::BSpline:
      return "bspline";
    case SmootherKind::MinSnap:
      return "minsnap";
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
    case SmoothingStatus::Ok:
      return "ok";
    case SmoothingStatus::RepairFailed:
      return "repair_failed";
    case SmoothingStatus::LimitsUnreachable:
      return "limits_unreachable";
    case SmoothingStatus::InputUnsafe:
      return "input_unsafe";
  }
  return "unknown";
}

namespace {

void fillStats(SmoothingResult& r, const Trajectory& traj) {
  r.duration_s = traj.duration();
  r.trajectory_length_m = traj.arcLength();
  const LimitBounds b = trajectoryLimitBounds(traj);
  r.max_speed_mps = b.max_speed_mps;
  r.max_accel_mps2 = b.max_accel_mps2;
  r.max_vertical_speed_mps = b.max_vertical_speed_mps;
  r.max_vertical_accel_mps2 = b.max_vertical_accel_mps2;
}

// The shortcut passes on the certified input; the certified input itself if their result fails
// a plain re-check (every shortcut was certified with S + margin, but the base checker's different
// query points may still fail one).
detail::PolylineCertificate shortcutWaypoints(const Path& input, const detail::PolylineCertificate& input_cert,
                                              const CollisionChecker& checker, const SmoothingOptions& opt,
                                              SmoothingResult& res) {
  if (opt.kind == SmootherKind::None) return input_cert;
  ShortcutOptions so = opt.shortcut;
  if (so.margin_m < 0.0 && opt.kind == SmootherKind::Shortcut) so.margin_m = 0.0;  // a polyline is flown as it is
  const ShortcutResult sr = shortcutPath(input, checker, so);
  detail::PolylineCertificate cert = detail::certifyPolyline(sr.path, checker);
  if (!cert.free) return input_cert;
  res.greedy_shortcuts = sr.greedy_shortcuts;
  res.random_shortcuts = sr.random_shortcuts;
  return cert;
}

}  // namespace

void SmoothingOptions::validate() const {
  limits.validate("limits.");
  shortcut.validate();
  auto requireNonNegative = [](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0)
      throw InvalidArgument(std::string(field) + ": must be >= 0 and finite, got " + num(v));
  };
  auto requireCount = [](int v, const char* field) {
    if (v < 0) throw InvalidArgument(std::string(field) + ": must be >= 0, got " + std::to_string(v));
  };
  if (!std::isfinite(sample_rate_hz) || !(sample_rate_hz > 0.0) || sample_rate_hz > 10000.0)
    throw InvalidArgument("sample_rate_hz: must be in (0, 10000], got " + num(sample_rate_hz));
  if (!std::isfinite(fixed_yaw_rad)) throw InvalidArgument("fixed_yaw_rad: must be finite, got " + num(fixed_yaw_rad));
  requireCount(repair.max_repairs, "repair.max_repairs");
  requireNonNegative(bspline.spacing_m, "bspline.spacing_m");
  requireCount(minsnap.max_time_iterations, "minsnap.max_time_iterations");
  requireNonNegative(minsnap.max_segment_m, "minsnap.max_segment_m");
  if (!std::isfinite(minsnap.corner_cut_m))
    throw InvalidArgument("minsnap.corner_cut_m: must be finite, got " + num(minsnap.corner_cut_m));
  requireCount(retime_iterations, "retime_iterations");
  if (!std::isfinite(max_duration_s) || !(max_duration_s > 0.0))
    throw InvalidArgument("max_duration_s: must be > 0 and finite, got " + num(max_duration_s));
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
  res.seed = opt.shortcut.seed;
  res.length_before_m = pathLength(rrt_path);
  auto finish = [&](SmoothingResult& r) {
    r.clearance_queries = checker.counters().clearance_queries - q0;
    r.trajectory.setYaw(opt.yaw_mode, opt.fixed_yaw_rad);
    r.smoothing_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  auto tooLong = [&](const std::string& why) {
    res.status = SmoothingStatus::LimitsUnreachable;
    res.trajectory = Trajectory();
    res.certified = false;
    res.message = why;
    return finish(res);
  };

  const Path input = detail::dropRepeats(rrt_path);
  const detail::PolylineCertificate input_cert = detail::certifyPolyline(input, checker);
  if (!input_cert.free) {
    res.status = SmoothingStatus::InputUnsafe;
    res.waypoints = input;
    res.length_after_m = pathLength(input);
    res.message = "input path not certified free: " + input_cert.why;
    return finish(res);
  }
  const detail::PolylineCertificate wp_cert = shortcutWaypoints(input, input_cert, checker, opt, res);
  const Path& waypoints = wp_cert.refined;
  res.waypoints = waypoints;
  res.length_after_m = pathLength(waypoints);

  // Any trajectory along the path needs at least length / vmax: reject hopeless limits up front.
  const double min_duration_s = res.length_after_m / opt.limits.max_speed_mps;
  if (min_duration_s > opt.max_duration_s)
    return tooLong("meeting the limits needs >= " + num(min_duration_s) + " s > max_duration_s " +
                   num(opt.max_duration_s));
  if (waypoints.size() < 2 || res.length_after_m <= 0.0) {
    res.status = SmoothingStatus::Ok;
    res.certified = true;
    res.min_clearance_m = wp_cert.min_clearance_m;
    res.message = "start equals goal: empty trajectory";
    return finish(res);
  }
  auto usePolyline = [&](const char* message) {
    res.trajectory = polylineTrajectory(waypoints, opt.limits);
    res.certified = true;
    res.min_clearance_m = wp_cert.min_clearance_m;
    fillStats(res, res.trajectory);
    res.message = message;
    if (res.duration_s > opt.max_duration_s) tooLong(tooLongWhy(res.duration_s, opt.max_duration_s));
  };

  if (opt.kind == SmootherKind::None || opt.kind == SmootherKind::Shortcut) {
    res.status = SmoothingStatus::Ok;
    usePolyline(opt.kind == SmootherKind::None ? "polyline trajectory on the input path"
                                               : "polyline trajectory on the shortcut path");
    return finish(res);
  }

  const detail::CurveOutcome co = opt.kind == SmootherKind::MinSnap
                                      ? detail::minSnapCurve(waypoints, checker, opt, res)
                                      : detail::bsplineCurve(waypoints, checker, opt, res);
  if (co.certified && !co.too_long) {
    res.status = SmoothingStatus::Ok;
    res.trajectory = co.trajectory;
    // Min-snap: report the chamfered polyline it flies through (its repair points and splits
    // lie on its edges), refined so every edge passes a plain checkSegment (path.csv, callers'
    // re-checks); in the unlikely case that fails, keep the certified shortcut polyline.
    if (opt.kind == SmootherKind::MinSnap && co.waypoints.size() >= 2) {
      const detail::PolylineCertificate cc = detail::certifyPolyline(co.waypoints, checker);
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
  // Repair budget exhausted, or a curve whose time allocation diverged (too long to fly while the
  // polyline is not: seen on paths that hug S in voxel corridors): return the certified polyline
  // instead, never the uncertified curve. A polyline too long as well is LimitsUnreachable.
  res.status = SmoothingStatus::RepairFailed;
  res.fallback_used = true;
  const std::string why = co.why + (co.too_long ? "; the curve is too long to fly after " : "; gave up after ") +
                          std::to_string(res.repairs) + " repair(s), returned the polyline fallback";
  usePolyline(why.c_str());
  return finish(res);
}

}  // namespace torrt
