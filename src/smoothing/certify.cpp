#include "torrt/smoothing/certify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace torrt {

namespace {

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * static_cast<double>(n - k + i) / static_cast<double>(i);
  return r;
}

// Coefficients (in u in [0,1]) of component-wise derivative `order` of the piece restricted to
// [tau0, tau0 + h]: Taylor expansion at tau0, q_k = p^(order+k)(tau0) h^k / k!.
Eigen::Matrix<double, 3, Eigen::Dynamic> restrictedDerivative(const PolyPiece& piece, int order, double tau0,
                                                              double h) {
  const int n = std::max(1, static_cast<int>(piece.coeffs.cols()) - order);
  Eigen::Matrix<double, 3, Eigen::Dynamic> q(3, n);
  double f = 1.0;  // h^k / k!
  for (int k = 0; k < n; ++k) {
    q.col(k) = piece.evaluate(tau0, order + k) * f;
    f *= h / static_cast<double>(k + 1);
  }
  return q;
}

// |q(u)|^2 as a polynomial in u (sum over axes of the self-convolution).
Eigen::VectorXd squaredNorm(const Eigen::Matrix<double, 3, Eigen::Dynamic>& q) {
  const int n = static_cast<int>(q.cols());
  Eigen::VectorXd s = Eigen::VectorXd::Zero(2 * n - 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s(i + j) += q.col(i).dot(q.col(j));
  return s;
}

double sampledMax(const Eigen::VectorXd& c, int samples) {
  double m = -std::numeric_limits<double>::infinity();
  for (int s = 0; s <= samples; ++s) {
    const double u = static_cast<double>(s) / samples;
    double v = 0.0;
    for (int k = static_cast<int>(c.size()) - 1; k >= 0; --k) v = v * u + c(k);
    m = std::max(m, v);
  }
  return m;
}

double boundWithRelTol(const Eigen::VectorXd& c, double rel_tol) {
  const double approx = std::abs(sampledMax(c, 8));
  return polynomialMaxBound(c, std::max(rel_tol * approx, 1e-12));
}

}  // namespace

double polynomialMaxBound(const Eigen::VectorXd& coeffs_unit, double abs_tol) {
  const int n = static_cast<int>(coeffs_unit.size()) - 1;
  if (n < 0) return 0.0;
  // Power -> Bernstein basis on [0, 1]: b_j = sum_{k<=j} C(j,k)/C(n,k) c_k. The polynomial lies in
  // the convex hull of its Bernstein coefficients, and b_0, b_n are its end values.
  Eigen::VectorXd b(n + 1);
  for (int j = 0; j <= n; ++j) {
    double s = 0.0;
    for (int k = 0; k <= j; ++k) s += binomial(j, k) / binomial(n, k) * coeffs_unit(k);
    b(j) = s;
  }
  double attained = std::max(b(0), b(n));
  double bound = -std::numeric_limits<double>::infinity();
  struct Item {
    Eigen::VectorXd b;
    int depth;
  };
  std::vector<Item> stack;
  stack.push_back({b, 0});
  constexpr int kMaxDepth = 40;
  while (!stack.empty()) {
    Item it = std::move(stack.back());
    stack.pop_back();
    const double ub = it.b.maxCoeff();
    attained = std::max({attained, it.b(0), it.b(n)});
    if (ub <= attained + abs_tol || it.depth >= kMaxDepth || n == 0) {
      bound = std::max(bound, ub);
      continue;
    }
    // de Casteljau at u = 1/2: the left/right control polygons of the two halves.
    Eigen::VectorXd work = it.b, left(n + 1), right(n + 1);
    for (int r = 0; r <= n; ++r) {
      left(r) = work(0);
      right(n - r) = work(n - r);
      for (int j = 0; j < n - r; ++j) work(j) = 0.5 * (work(j) + work(j + 1));
    }
    stack.push_back({std::move(right), it.depth + 1});
    stack.push_back({std::move(left), it.depth + 1});
  }
  return std::max(bound, attained);
}

double pieceSpeedBound(const PolyPiece& piece, double tau0, double tau1, double rel_tol) {
  const double h = tau1 - tau0;
  if (!(h > 0.0)) return piece.evaluate(tau0, 1).norm();
  const Eigen::VectorXd s2 = squaredNorm(restrictedDerivative(piece, 1, tau0, h));
  return std::sqrt(std::max(0.0, boundWithRelTol(s2, rel_tol)));
}

LimitBounds pieceLimitBounds(const PolyPiece& piece, double rel_tol, bool vertical) {
  LimitBounds out;
  const double h = piece.duration_s;
  const auto v = restrictedDerivative(piece, 1, 0.0, h);
  const auto a = restrictedDerivative(piece, 2, 0.0, h);
  out.max_speed_mps = std::sqrt(std::max(0.0, boundWithRelTol(squaredNorm(v), rel_tol)));
  out.max_accel_mps2 = std::sqrt(std::max(0.0, boundWithRelTol(squaredNorm(a), rel_tol)));
  if (!vertical) return out;
  const Eigen::VectorXd vz = v.row(2).transpose(), az = a.row(2).transpose();
  out.max_vertical_speed_mps = std::max({0.0, boundWithRelTol(vz, rel_tol), boundWithRelTol(-vz, rel_tol)});
  out.max_vertical_accel_mps2 = std::max({0.0, boundWithRelTol(az, rel_tol), boundWithRelTol(-az, rel_tol)});
  return out;
}

LimitBounds trajectoryLimitBounds(const Trajectory& trajectory, double rel_tol) {
  LimitBounds out;
  for (const auto& piece : trajectory.pieces()) {
    const LimitBounds b = pieceLimitBounds(piece, rel_tol);
    out.max_speed_mps = std::max(out.max_speed_mps, b.max_speed_mps);
    out.max_accel_mps2 = std::max(out.max_accel_mps2, b.max_accel_mps2);
    out.max_vertical_speed_mps = std::max(out.max_vertical_speed_mps, b.max_vertical_speed_mps);
    out.max_vertical_accel_mps2 = std::max(out.max_vertical_accel_mps2, b.max_vertical_accel_mps2);
  }
  return out;
}

double limitStretch(const LimitBounds& b, const KinematicLimits& l) {
  double alpha = std::max(b.max_speed_mps / l.max_speed_mps, std::sqrt(b.max_accel_mps2 / l.max_accel_mps2));
  if (l.max_vertical_speed_mps) alpha = std::max(alpha, b.max_vertical_speed_mps / *l.max_vertical_speed_mps);
  if (l.max_vertical_accel_mps2)
    alpha = std::max(alpha, std::sqrt(b.max_vertical_accel_mps2 / *l.max_vertical_accel_mps2));
  return alpha;
}

bool withinLimits(const LimitBounds& b, const KinematicLimits& l) {
  constexpr double kSlack = 1.0 + 1e-6;
  bool ok = b.max_speed_mps <= l.max_speed_mps * kSlack && b.max_accel_mps2 <= l.max_accel_mps2 * kSlack;
  if (l.max_vertical_speed_mps) ok = ok && b.max_vertical_speed_mps <= *l.max_vertical_speed_mps * kSlack;
  if (l.max_vertical_accel_mps2) ok = ok && b.max_vertical_accel_mps2 <= *l.max_vertical_accel_mps2 * kSlack;
  return ok;
}

CurveCertificate certifyTrajectory(const Trajectory& trajectory, const CollisionChecker& checker, double min_margin_m) {
  CurveCertificate cert;
  cert.min_clearance_m = std::numeric_limits<double>::infinity();
  const double s = checker.safeDistance();
  // Never march on a vanishing margin: it would need unboundedly many queries.
  const double min_margin = std::max(min_margin_m, 1e-3 * s);
  const Aabb& box = checker.cspace();
  constexpr std::uint64_t kMaxQueries = 2000000;
  auto fail = [&](PointStatus why, double t, std::size_t piece, const Vec3& p) {
    cert.certified = false;
    cert.reason = why;
    cert.t_blocked_s = t;
    cert.piece = piece;
    cert.blocked_at = p;
    return cert;
  };
  for (std::size_t i = 0; i < trajectory.pieceCount(); ++i) {
    const PolyPiece& piece = trajectory.pieces()[i];
    const double t_start = trajectory.pieceStart(i);
    // A certified speed bound over the whole piece (|p(t) - p(t0)| <= V |t - t0|).
    const double v_bound = pieceSpeedBound(piece, 0.0, piece.duration_s);
    double tau = 0.0;
    while (true) {
      const Vec3 p = piece.evaluate(tau, 0);
      const PointCheck pc = checker.checkPoint(p);
      ++cert.queries;
      cert.min_clearance_m = std::min(cert.min_clearance_m, pc.clearance_m);
      if (!pc.free()) return fail(pc.status, t_start + tau, i, p);
      // The ball of radius r about p is >= S from the obstacles (1-Lipschitz distance) and, with
      // the box margin, inside the C-space.
      double r = pc.clearance_m - s;
      if (!box.empty()) {
        const Vec3 lo = p - box.min_m, hi = box.max_m - p;
        r = std::min({r, lo.minCoeff(), hi.minCoeff()});
      }
      if (r < min_margin || cert.queries > kMaxQueries) return fail(PointStatus::Uncertified, t_start + tau, i, p);
      if (v_bound <= 0.0) break;  // a stationary piece: one free point certifies it
      tau += r / v_bound;
      if (tau >= piece.duration_s) break;
    }
  }
  cert.certified = true;
  cert.reason = PointStatus::Free;
  if (!std::isfinite(cert.min_clearance_m)) cert.min_clearance_m = 0.0;
  return cert;
}

}  // namespace torrt
