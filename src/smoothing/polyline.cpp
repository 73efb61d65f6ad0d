#include "torrt/smoothing/polyline.hpp"

#include <Eigen/Geometry>  // cross()

#include <cmath>
#include <utility>
#include <vector>

namespace torrt {

Trajectory polylineTrajectory(const Path& path, const KinematicLimits& limits) {
  // Collinear runs are flown as one segment (no stop at a vertex that is not a corner).
  Path w;
  for (const Vec3& p : path) {
    if (!w.empty() && (p - w.back()).norm() <= 1e-12) continue;
    if (w.size() >= 2) {
      const Vec3 a = w.back() - w[w.size() - 2], b = p - w.back();
      if (a.cross(b).norm() <= 1e-9 * a.norm() * b.norm() && a.dot(b) > 0.0)
        w.back() = p;
      else
        w.push_back(p);
    } else {
      w.push_back(p);
    }
  }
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
    const DirectionalLimits l = limits.along(d);
    double v = l.speed_mps;
    const double a = l.accel_mps2;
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
