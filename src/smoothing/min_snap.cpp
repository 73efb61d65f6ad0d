#include "torrt/smoothing/min_snap.hpp"

#include "torrt/core/error.hpp"

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <numeric>
#include <sstream>

namespace torrt {

namespace {

using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat3 = Eigen::Matrix3d;
using Mat43 = Eigen::Matrix<double, 4, 3>;  // rows p, v, a, j at a waypoint; columns x, y, z

// Unit-duration building blocks (T = 1), computed once.
//   M1: endpoint derivatives e = [q(0) q'(0) q''(0) q'''(0) q(1) q'(1) q''(1) q'''(1)] -> power
//       coefficients of the degree-7 Hermite polynomial q on [0, 1] (M1 = A1^-1).
//   H1: snap cost int_0^1 (q'''')^2 du = e^T H1 e  (H1 = M1^T Q1 M1).
struct UnitBasis {
  Mat8 m1;
  Mat8 h1;
};

const UnitBasis& unitBasis() {
  static const UnitBasis basis = [] {
    Mat8 a1 = Mat8::Zero();
    for (int r = 0; r < 4; ++r) {
      for (int k = r; k < 8; ++k) {
        double f = 1.0;
        for (int j = 0; j < r; ++j) f *= static_cast<double>(k - j);  // k!/(k-r)!
        if (k == r) a1(r, k) = f;                                     // derivative r at u = 0
        a1(4 + r, k) = f;                                             // derivative r at u = 1
      }
    }
    Mat8 q1 = Mat8::Zero();
    for (int a = 4; a < 8; ++a)
      for (int b = 4; b < 8; ++b) {
        const double fa = a * (a - 1) * (a - 2) * (a - 3), fb = b * (b - 1) * (b - 2) * (b - 3);
        q1(a, b) = fa * fb / static_cast<double>(a + b - 7);
      }
    UnitBasis out;
    out.m1 = a1.fullPivLu().inverse();
    out.h1 = out.m1.transpose() * q1 * out.m1;
    out.h1 = 0.5 * (out.h1 + out.h1.transpose()).eval();
    return out;
  }();
  return basis;
}

// Per-segment cost matrix in real-time derivatives: H(T) = T^-7 D H1 D.
Mat8 segmentHessian(double t) {
  const Mat8& h1 = unitBasis().h1;
  const double p[8] = {1.0, t, t * t, t * t * t, 1.0, t, t * t, t * t * t};
  const double s = 1.0 / std::pow(t, 7);
  Mat8 h;
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) h(r, c) = s * p[r] * p[c] * h1(r, c);
  return h;
}

void checkInputs(const Path& waypoints, const std::vector<double>& durations_s) {
  if (waypoints.size() < 2)
    throw InvalidArgument("min-snap: waypoints must have >= 2 points, got " + std::to_string(waypoints.size()));
  if (durations_s.size() + 1 != waypoints.size()) {
    std::ostringstream os;
    os << "min-snap: durations_s must have waypoints-1 = " << waypoints.size() - 1 << " entries, got "
       << durations_s.size();
    throw InvalidArgument(os.str());
  }
  for (std::size_t i = 0; i < durations_s.size(); ++i)
    if (!(durations_s[i] > 0.0) || !std::isfinite(durations_s[i])) {
      std::ostringstream os;
      os << "min-snap: durations_s[" << i << "] must be > 0 and finite, got " << durations_s[i];
      throw InvalidArgument(os.str());
    }
}

// Solves for the free derivatives (v, a, j at interior waypoints). Returns derivatives at every
// waypoint (ends: rest).
std::vector<Mat43> solveJointDerivatives(const Path& w, const std::vector<double>& t) {
  const std::size_t n_seg = t.size();
  std::vector<Mat43> d(n_seg + 1, Mat43::Zero());
  for (std::size_t k = 0; k <= n_seg; ++k) d[k].row(0) = w[k].transpose();
  if (n_seg < 2) return d;

  std::vector<Mat8> h(n_seg);
  for (std::size_t i = 0; i < n_seg; ++i) h[i] = segmentHessian(t[i]);

  // Unknown y_k (3x3: rows v/a/j, cols x/y/z) for k = 1..N-1. Stationarity of
  // sum_i d_i^T H_i d_i in y_k:
  //   H_{k-1}[E,S] y_{k-1} + (H_{k-1}[E,E] + H_k[S,S]) y_k + H_k[S,E] y_{k+1}
  //     = -(H_{k-1}[E,P] [p_{k-1}; p_k] + H_k[S,P] [p_k; p_{k+1}])
  // with S = {1,2,3} (start v,a,j), E = {5,6,7} (end v,a,j), P = {0,4} (positions).
  const std::size_t m = n_seg - 1;
  std::vector<Eigen::LLT<Mat3>> llt(m);
  std::vector<Mat3> upper(m), rhs(m);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t k = j + 1;
    const Mat8& hp = h[k - 1];
    const Mat8& hn = h[k];
    Mat3 diag = hp.block<3, 3>(5, 5) + hn.block<3, 3>(1, 1);
    upper[j] = hn.block<3, 3>(1, 5);
    Mat3 r = -(hp.block<3, 1>(5, 0) * w[k - 1].transpose() + hp.block<3, 1>(5, 4) * w[k].transpose() +
               hn.block<3, 1>(1, 0) * w[k].transpose() + hn.block<3, 1>(1, 4) * w[k + 1].transpose());
    if (j > 0) {
      // Block elimination of y_{k-1}: the lower block is upper[j-1]^T (H is symmetric).
      const Mat3 x = llt[j - 1].solve(upper[j - 1]);
      const Mat3 xr = llt[j - 1].solve(rhs[j - 1]);
      diag -= upper[j - 1].transpose() * x;
      r -= upper[j - 1].transpose() * xr;
    }
    llt[j].compute(diag);
    rhs[j] = r;
  }
  Mat3 next = Mat3::Zero();
  for (std::size_t jj = m; jj-- > 0;) {
    const Mat3 y = llt[jj].solve(rhs[jj] - (jj + 1 < m ? Mat3(upper[jj] * next) : Mat3::Zero()));
    d[jj + 1].block<3, 3>(1, 0) = y;
    next = y;
  }
  return d;
}

// Normalised endpoint derivatives of segment i (8x3).
Eigen::Matrix<double, 8, 3> normalisedEnds(const Mat43& a, const Mat43& b, double t) {
  Eigen::Matrix<double, 8, 3> e;
  double f = 1.0;
  for (int r = 0; r < 4; ++r) {
    e.row(r) = a.row(r) * f;
    e.row(4 + r) = b.row(r) * f;
    f *= t;
  }
  return e;
}

}  // namespace

Trajectory minSnapFixedTime(const Path& waypoints, const std::vector<double>& durations_s, double* cost) {
  checkInputs(waypoints, durations_s);
  const std::vector<Mat43> d = solveJointDerivatives(waypoints, durations_s);
  const UnitBasis& basis = unitBasis();
  std::vector<PolyPiece> pieces(durations_s.size());
  double total = 0.0;
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    const double t = durations_s[i];
    const Eigen::Matrix<double, 8, 3> e = normalisedEnds(d[i], d[i + 1], t);
    if (cost) total += (e.transpose() * basis.h1 * e).trace() / std::pow(t, 7);
    const Eigen::Matrix<double, 8, 3> qc = basis.m1 * e;  // coefficients in u = tau / T
    PolyPiece& piece = pieces[i];
    piece.duration_s = t;
    piece.coeffs.resize(3, 8);
    double f = 1.0;
    for (int k = 0; k < 8; ++k) {
      piece.coeffs.col(k) = qc.row(k).transpose() * f;  // c_k = q_k / T^k
      f /= t;
    }
  }
  if (cost) *cost = total;
  return Trajectory(std::move(pieces));
}

double minSnapCostAndGradient(const Path& waypoints, const std::vector<double>& durations_s,
                              std::vector<double>* gradient) {
  checkInputs(waypoints, durations_s);
  const std::vector<Mat43> d = solveJointDerivatives(waypoints, durations_s);
  const Mat8& h1 = unitBasis().h1;
  if (gradient) gradient->assign(durations_s.size(), 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    const double t = durations_s[i];
    const Eigen::Matrix<double, 8, 3> e = normalisedEnds(d[i], d[i + 1], t);
    const double ci = (e.transpose() * h1 * e).trace() / std::pow(t, 7);
    total += ci;
    if (gradient) {
      // Envelope theorem: the free derivatives are optimal, so dJ/dT_i is the partial derivative
      // at fixed real-time derivatives: d/dT [T^-7 e^T H1 e] with de/dT = D' d,
      // D' = diag(0, 1, 2T, 3T^2, 0, 1, 2T, 3T^2).
      Eigen::Matrix<double, 8, 3> de = Eigen::Matrix<double, 8, 3>::Zero();
      for (int r = 1; r < 4; ++r) {
        const double f = r * std::pow(t, r - 1);
        de.row(r) = d[i].row(r) * f;
        de.row(4 + r) = d[i + 1].row(r) * f;
      }
      (*gradient)[i] = -7.0 * ci / t + 2.0 * (e.transpose() * h1 * de).trace() / std::pow(t, 7);
    }
  }
  return total;
}

namespace {

// J(x) = (snap(T) + rho sum T) / scale with T_i = exp(x_i): log-times keep T > 0 unconstrained.
class SnapTimeCost final : public ceres::FirstOrderFunction {
 public:
  SnapTimeCost(const Path& waypoints, double rho, double scale) : waypoints_(waypoints), rho_(rho), scale_(scale) {}

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const int n = NumParameters();
    std::vector<double> t(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      if (!(std::abs(x[i]) < 50.0)) return false;  // e^50: far outside any sensible time
      t[static_cast<std::size_t>(i)] = std::exp(x[i]);
    }
    std::vector<double> g;
    const double snap = minSnapCostAndGradient(waypoints_, t, gradient ? &g : nullptr);
    const double sum_t = std::accumulate(t.begin(), t.end(), 0.0);
    *cost = (snap + rho_ * sum_t) / scale_;
    if (!std::isfinite(*cost)) return false;
    if (gradient)
      for (int i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        gradient[i] = (g[u] + rho_) * t[u] / scale_;
      }
    return true;
  }
  int NumParameters() const override { return static_cast<int>(waypoints_.size()) - 1; }

 private:
  const Path& waypoints_;
  double rho_;
  double scale_;
};

}  // namespace

TimeAllocation allocateMinSnapTimes(const Path& waypoints, const std::vector<double>& initial_s, int max_iterations) {
  checkInputs(waypoints, initial_s);
  if (max_iterations < 0)
    throw InvalidArgument("min-snap: max_iterations must be >= 0, got " + std::to_string(max_iterations));
  TimeAllocation out;
  out.durations_s = initial_s;
  const double snap0 = minSnapCostAndGradient(waypoints, initial_s, nullptr);
  const double sum0 = std::accumulate(initial_s.begin(), initial_s.end(), 0.0);
  // Homogeneity: snap(a T) = a^-7 snap(T), so d/da [snap(aT) + rho a sum T] = 0 at a = 1 iff
  // rho = 7 snap(T0) / sum T0. The initial guess is then optimal in scale and the cost is ~1.
  const double rho = 7.0 * snap0 / sum0;
  const double scale = snap0 + rho * sum0;
  out.initial_cost = 1.0;
  out.final_cost = 1.0;
  if (initial_s.size() < 2 || max_iterations == 0 || !(scale > 0.0) || !std::isfinite(scale)) {
    out.converged = true;
    out.message = "nothing to optimise";
    return out;
  }
  std::vector<double> x(initial_s.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::log(initial_s[i]);
  ceres::GradientProblem problem(new SnapTimeCost(waypoints, rho, scale));
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::LBFGS;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-7;
  options.gradient_tolerance = 1e-8;
  options.parameter_tolerance = 1e-8;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, x.data(), &summary);
  out.iterations = static_cast<int>(summary.iterations.size() > 0 ? summary.iterations.size() - 1 : 0);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  if (summary.termination_type == ceres::CONVERGENCE || summary.termination_type == ceres::NO_CONVERGENCE ||
      summary.termination_type == ceres::USER_SUCCESS) {
    for (std::size_t i = 0; i < x.size(); ++i) out.durations_s[i] = std::exp(x[i]);
    out.final_cost = summary.final_cost;
  }
  return out;
}

}  // namespace torrt
