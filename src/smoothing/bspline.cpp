#include "torrt/smoothing/bspline.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace torrt {

Trajectory uniformCubicBSpline(const Path& q, double span_duration_s) {
  if (q.size() < 4)
    throw InvalidArgument("B-spline: control_points must have >= 4 points, got " + std::to_string(q.size()));
  if (!(span_duration_s > 0.0) || !std::isfinite(span_duration_s)) {
    std::ostringstream os;
    os << "B-spline: span_duration_s must be > 0, got " << span_duration_s;
    throw InvalidArgument(os.str());
  }
  const double s = span_duration_s;
  std::vector<PolyPiece> pieces(q.size() - 3);
  for (std::size_t k = 0; k + 3 < q.size(); ++k) {
    const Vec3 &q0 = q[k], &q1 = q[k + 1], &q2 = q[k + 2], &q3 = q[k + 3];
    // Power form of the uniform cubic basis, then u = tau / s.
    PolyPiece& piece = pieces[k];
    piece.duration_s = s;
    piece.coeffs.resize(3, 4);
    piece.coeffs.col(0) = (q0 + 4.0 * q1 + q2) / 6.0;
    piece.coeffs.col(1) = (q2 - q0) / 2.0 / s;
    piece.coeffs.col(2) = (q0 - 2.0 * q1 + q2) / 2.0 / (s * s);
    piece.coeffs.col(3) = (-q0 + 3.0 * q1 - 3.0 * q2 + q3) / 6.0 / (s * s * s);
  }
  return Trajectory(std::move(pieces));
}

Trajectory polylineTrajectory(const Path& w, const KinematicLimits& limits) {
  std::vector<PolyPiece> pieces;
  auto add = [&](const Vec3& c0, const Vec3& c1, const Vec3& c2, double dur) {
    if (!(dur > 1e-12)) return;
    PolyPiece p;
    p.duration_s = dur;
    p.coeffs.resize(3, 3);
    p.coeffs.col(0) = c0;
    p.coeffs.col(1) = c1;
    p.coeffs.col(2) = c2;
    pieces.push_back(std::move(p));
  };
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Vec3 d = w[i + 1] - w[i];
    const double len = d.norm();
    if (len <= 1e-12) continue;
    const Vec3 u = d / len;
    const double uz = std::abs(u.z());
    double v = limits.max_speed_mps, a = limits.max_accel_mps2;
    if (limits.max_vertical_speed_mps && uz > 0.0) v = std::min(v, *limits.max_vertical_speed_mps / uz);
    if (limits.max_vertical_accel_mps2 && uz > 0.0) a = std::min(a, *limits.max_vertical_accel_mps2 / uz);
    // Trapezoid if the segment is long enough to reach v, else a triangle peaking at sqrt(a len).
    double t_acc = v / a;
    double d_acc = 0.5 * a * t_acc * t_acc;
    if (2.0 * d_acc > len) {
      t_acc = std::sqrt(len / a);
      d_acc = 0.5 * len;
      v = a * t_acc;
    }
    const double t_cruise = (len - 2.0 * d_acc) / v;
    add(w[i], Vec3::Zero(), 0.5 * a * u, t_acc);
    const Vec3 p1 = w[i] + d_acc * u;
    add(p1, v * u, Vec3::Zero(), t_cruise);
    const Vec3 p2 = w[i + 1] - d_acc * u;
    add(p2, v * u, -0.5 * a * u, t_acc);
  }
  return Trajectory(std::move(pieces));
}

}  // namespace torrt
