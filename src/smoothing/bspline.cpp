#include "torrt/smoothing/bspline.hpp"

#include "torrt/core/error.hpp"

#include <Eigen/LU>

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

namespace {

// de Boor: the cubic B-spline at t in knot span [knots[k], knots[k+1]), control points q[k-3..k].
Vec3 deBoor(const Path& q, const std::vector<double>& knots, std::size_t k, double t) {
  Vec3 d[4] = {q[k - 3], q[k - 2], q[k - 1], q[k]};
  for (int r = 1; r <= 3; ++r)
    for (int j = 3; j >= r; --j) {
      const std::size_t i = k - 3 + static_cast<std::size_t>(j);
      const double den = knots[i + 4 - static_cast<std::size_t>(r)] - knots[i];
      const double alpha = den > 0.0 ? (t - knots[i]) / den : 0.0;
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  return d[3];
}

}  // namespace

Trajectory cubicBSpline(const Path& q, const std::vector<double>& intervals) {
  if (q.size() < 4)
    throw InvalidArgument("B-spline: control_points must have >= 4 points, got " + std::to_string(q.size()));
  if (intervals.size() != q.size() + 3) {
    std::ostringstream os;
    os << "B-spline: knot_intervals_s must have control_points + 3 = " << q.size() + 3 << " entries, got "
       << intervals.size();
    throw InvalidArgument(os.str());
  }
  std::vector<double> knots(intervals.size() + 1, 0.0);
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (!(intervals[i] > 0.0) || !std::isfinite(intervals[i])) {
      std::ostringstream os;
      os << "B-spline: knot_intervals_s[" << i << "] must be > 0, got " << intervals[i];
      throw InvalidArgument(os.str());
    }
    knots[i + 1] = knots[i] + intervals[i];
  }
  // Power form per span from the values at u = 0, 1/3, 2/3, 1 (the inverse of that Vandermonde
  // matrix is fixed; in u the conditioning does not depend on the span length).
  static const Eigen::Matrix4d kInvVandermonde = [] {
    Eigen::Matrix4d v;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v(r, c) = std::pow(r / 3.0, c);
    return Eigen::Matrix4d(v.inverse());
  }();
  std::vector<PolyPiece> pieces;
  pieces.reserve(q.size() - 3);
  for (std::size_t k = 3; k < q.size(); ++k) {
    const double h = intervals[k];
    Eigen::Matrix<double, 3, 4> values;
    for (int s = 0; s < 4; ++s) values.col(s) = deBoor(q, knots, k, knots[k] + h * s / 3.0);
    const Eigen::Matrix<double, 3, 4> cu = values * kInvVandermonde.transpose();  // coefficients in u
    PolyPiece piece;
    piece.duration_s = h;
    piece.coeffs.resize(3, 4);
    double f = 1.0;
    for (int j = 0; j < 4; ++j) {
      piece.coeffs.col(j) = cu.col(j) * f;
      f /= h;
    }
    pieces.push_back(std::move(piece));
  }
  return Trajectory(std::move(pieces));
}

}  // namespace torrt
