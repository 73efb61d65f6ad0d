// The B-spline smoother: a cubic B-spline in time on the densified shortcut polyline, retimed and
// stretched onto the limits, certified, and repaired by tightening or refining control points.
#include "smoothing/curves.hpp"

#include "torrt/smoothing/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace torrt::detail {

namespace {

// Non-uniform knots: knot interval = span duration, so the curve stays C2 for any timing. Start
// uniform, retime the spans toward the limits (retimeToLimits), then stretch uniformly onto them.
Trajectory timedBSpline(const Path& q, const KinematicLimits& limits, int iterations) {
  const std::size_t spans = q.size() - 3;
  auto curve = [&](const std::vector<double>& d) {
    // Knot intervals outside the domain [t_3, t_n] mirror the first / last span.
    std::vector<double> iv;
    iv.reserve(q.size() + 3);
    for (int k = 0; k < 3; ++k) iv.push_back(d.front());
    iv.insert(iv.end(), d.begin(), d.end());
    for (int k = 0; k < 3; ++k) iv.push_back(d.back());
    return cubicBSpline(q, iv);
  };
  const std::vector<double> d = retimeToLimits(curve, std::vector<double>(spans, 1.0), limits, iterations);
  return fitToLimits(curve(d), limits);
}

// A control point of the B-spline; repeated `multiplicity` times in the control polygon.
struct Ctrl {
  Vec3 p;
  int multiplicity;
  bool corner;  ///< a waypoint of the polyline (tightening it pulls the curve onto the corner)
};

}  // namespace

// Repairs raise the multiplicity of the offending corner's control point (multiplicity 3 puts the
// curve on the polyline there), else halve the control spacing over the offending span.
CurveOutcome bsplineCurve(const Path& waypoints, const CollisionChecker& checker, const SmoothingOptions& opt,
                          SmoothingResult& res) {
  CurveOutcome out;
  out.waypoints = waypoints;
  const double h = opt.bspline.spacing_m > 0.0 ? opt.bspline.spacing_m : checker.safeDistance();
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
    CurveCertificate cert;
    if (settleCurve(timedBSpline(q, opt.limits, opt.retime_iterations), checker, opt.max_duration_s, "B-spline", "span",
                    out, &cert))
      return out;
    if (res.repairs >= opt.repair.max_repairs) return out;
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

}  // namespace torrt::detail
