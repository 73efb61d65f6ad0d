// Min-snap: closed-form cases, an independent dense KKT oracle, continuity, boundary conditions,
// finite-difference checks of derivatives and of the cost gradient, time allocation.
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"
#include "torrt/smoothing/min_snap.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

Path randomWaypoints(Rng& rng, int n) {
  Path w;
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    w.push_back(p);
    p += uniformVec(rng, Vec3(2.0, -6.0, -2.0), Vec3(10.0, 6.0, 2.0));
  }
  return w;
}

std::vector<double> randomTimes(Rng& rng, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(rng.uniform(0.5, 4.0));
  return t;
}

// The unique rest-to-rest degree-7 polynomial on [0, 1]: 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7.
double restToRest(double s) { return s * s * s * s * (35.0 - 84.0 * s + 70.0 * s * s - 20.0 * s * s * s); }

TEST(MinSnap, SingleSegmentIsTheRestToRestPolynomial) {
  const Path w{Vec3(1, 2, 3), Vec3(11, -2, 5)};
  const double t = 4.0;
  const Trajectory traj = minSnapFixedTime(w, {t});
  for (double tt = 0.0; tt <= t; tt += 0.1) {
    const Vec3 expect = w[0] + (w[1] - w[0]) * restToRest(tt / t);
    EXPECT_LT((traj.evaluate(tt) - expect).norm(), 1e-9) << tt;
  }
}

TEST(MinSnap, TwoEqualCollinearSegmentsEqualOnePolynomial) {
  // Through 0, 1, 2 with T1 = T2 = T, the single rest-to-rest polynomial over 2T passes through 1
  // at t = T (odd symmetry), so it is also the constrained optimum: v(T) = 2 * 140/64 / (2T).
  const double t = 1.5;
  const Path w{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  const Trajectory traj = minSnapFixedTime(w, {t, t});
  for (double tt = 0.0; tt <= 2 * t; tt += 0.05)
    EXPECT_NEAR(traj.evaluate(tt).x(), 2.0 * restToRest(tt / (2 * t)), 1e-9) << tt;
  EXPECT_NEAR(traj.evaluate(t, 1).x(), 2.0 * (140.0 / 64.0) / (2.0 * t), 1e-9);
  EXPECT_NEAR(traj.evaluate(t, 2).x(), 0.0, 1e-9);
}

TEST(MinSnap, SymmetricOutAndBackStopsAtTheTurn) {
  // 0 -> 1 -> 0 with equal times: even symmetry about t = T forces v = j = 0 there.
  const double t = 2.0;
  const Trajectory traj = minSnapFixedTime({Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero()}, {t, t});
  EXPECT_NEAR(traj.evaluate(t, 1).x(), 0.0, 1e-10);
  EXPECT_NEAR(traj.evaluate(t, 3).x(), 0.0, 1e-10);
  EXPECT_LT(traj.evaluate(t, 2).x(), 0.0);  // decelerating through the turn
}

// Independent oracle: the same QP solved densely over all 8N coefficients per axis with a KKT
// system: min sum c_i^T Q_i c_i s.t. positions, rest ends, and C^3 at the joints (the optimum
// makes the rest continuous by itself). For conditioning the variables are the unit-time
// coefficients q_k = c_k T^k of each segment (a diagonal change of variables, nothing shared with
// the Hermite / block-tridiagonal solver under test).
Eigen::MatrixXd denseKktCoefficients(const Path& w, const std::vector<double>& t, int axis) {
  const int n = static_cast<int>(t.size());
  const int nv = 8 * n;
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(nv, nv);
  auto fall = [](int k, int r) {
    double f = 1.0;
    for (int j = 0; j < r; ++j) f *= (k - j);
    return f;
  };
  for (int i = 0; i < n; ++i)
    for (int a = 4; a < 8; ++a)
      for (int b = 4; b < 8; ++b) q(8 * i + a, 8 * i + b) = fall(a, 4) * fall(b, 4) / (a + b - 7) / std::pow(t[i], 7);
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  auto derivRow = [&](int seg, double tau, int r) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(nv);
    // d^r/dt^r of sum q_k (t/T)^k at t = tau.
    const double tt = t[static_cast<std::size_t>(seg)];
    for (int k = r; k < 8; ++k) row(8 * seg + k) = fall(k, r) * std::pow(tau / tt, k - r) / std::pow(tt, r);
    return row;
  };
  for (int i = 0; i < n; ++i) {
    rows.push_back(derivRow(i, 0.0, 0));
    rhs.push_back(w[i](axis));
    rows.push_back(derivRow(i, t[i], 0));
    rhs.push_back(w[i + 1](axis));
  }
  for (int r = 1; r <= 3; ++r) {
    rows.push_back(derivRow(0, 0.0, r));
    rhs.push_back(0.0);
    rows.push_back(derivRow(n - 1, t[n - 1], r));
    rhs.push_back(0.0);
  }
  for (int i = 0; i + 1 < n; ++i)
    for (int r = 1; r <= 3; ++r) {
      rows.push_back(derivRow(i, t[i], r) - derivRow(i + 1, 0.0, r));
      rhs.push_back(0.0);
    }
  const int nc = static_cast<int>(rows.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + nc, nv + nc);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nv + nc);
  kkt.topLeftCorner(nv, nv) = 2.0 * q;
  for (int c = 0; c < nc; ++c) {
    kkt.block(nv + c, 0, 1, nv) = rows[static_cast<std::size_t>(c)].transpose();
    kkt.block(0, nv + c, nv, 1) = rows[static_cast<std::size_t>(c)];
    b(nv + c) = rhs[static_cast<std::size_t>(c)];
  }
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(b);
  EXPECT_LT((kkt * sol - b).norm(), 1e-8 * std::max(1.0, b.norm())) << "oracle solve is inaccurate";
  // Back from the unit-time variables q_k = c_k T^k to real-time coefficients.
  Eigen::VectorXd c = sol.head(nv);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 8; ++k) c(8 * i + k) /= std::pow(t[static_cast<std::size_t>(i)], k);
  return c;
}

class MinSnapOracle : public ::testing::TestWithParam<int> {};

TEST_P(MinSnapOracle, MatchesDenseKktSolve) {
  Rng rng(100 + static_cast<std::uint64_t>(GetParam()));
  const int n_seg = GetParam();
  const Path w = randomWaypoints(rng, n_seg + 1);
  const std::vector<double> t = randomTimes(rng, n_seg);
  double cost = 0.0;
  const Trajectory traj = minSnapFixedTime(w, t, &cost);
  double oracle_cost = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd c = denseKktCoefficients(w, t, axis);
    for (int i = 0; i < n_seg; ++i) {
      const auto& piece = traj.pieces()[static_cast<std::size_t>(i)];
      for (int k = 0; k < 8; ++k) {
        const double scale = std::max(1.0, std::abs(c(8 * i + k)));
        EXPECT_NEAR(piece.coeffs(axis, k), c(8 * i + k), 1e-6 * scale) << "seg " << i << " k " << k;
      }
      for (int a = 4; a < 8; ++a)
        for (int b = 4; b < 8; ++b) {
          const double fa = a * (a - 1) * (a - 2) * (a - 3), fb = b * (b - 1) * (b - 2) * (b - 3);
          oracle_cost +=
              c(8 * i + a) * c(8 * i + b) * fa * fb * std::pow(t[static_cast<std::size_t>(i)], a + b - 7) / (a + b - 7);
        }
    }
  }
  EXPECT_NEAR(cost, oracle_cost, 1e-7 * std::max(1.0, oracle_cost));
}
INSTANTIATE_TEST_SUITE_P(Segments, MinSnapOracle, ::testing::Values(1, 2, 3, 5, 8, 13));

TEST(MinSnap, ContinuousUpToSixthDerivativeAndRestAtEnds) {
  Rng rng(7);
  const Path w = randomWaypoints(rng, 9);
  const std::vector<double> t = randomTimes(rng, 8);
  const Trajectory traj = minSnapFixedTime(w, t);
  for (std::size_t i = 0; i + 1 < traj.pieceCount(); ++i) {
    const auto& a = traj.pieces()[i];
    const auto& b = traj.pieces()[i + 1];
    EXPECT_LT((a.evaluate(a.duration_s, 0) - w[i + 1]).norm(), 1e-9);
    EXPECT_LT((b.evaluate(0.0, 0) - w[i + 1]).norm(), 1e-9);
    for (int r = 1; r <= 6; ++r) {
      const Vec3 da = a.evaluate(a.duration_s, r), db = b.evaluate(0.0, r);
      EXPECT_LT((da - db).norm(), 1e-6 * std::max(1.0, da.norm())) << "joint " << i << " order " << r;
    }
  }
  for (int r = 1; r <= 3; ++r) {
    EXPECT_LT(traj.evaluate(0.0, r).norm(), 1e-9) << r;
    EXPECT_LT(traj.evaluate(traj.duration(), r).norm(), 1e-9) << r;
  }
  EXPECT_LT((traj.evaluate(0.0) - w.front()).norm(), 1e-12);
  EXPECT_LT((traj.evaluate(traj.duration()) - w.back()).norm(), 1e-9);
}

TEST(MinSnap, DerivativesMatchFiniteDifferences) {
  Rng rng(8);
  const Path w = randomWaypoints(rng, 6);
  const Trajectory traj = minSnapFixedTime(w, randomTimes(rng, 5));
  const double h = 1e-5;
  for (double t = 0.05; t < traj.duration() - 0.05; t += 0.173) {
    for (int k = 0; k < 4; ++k) {
      const Vec3 fd = (traj.evaluate(t + h, k) - traj.evaluate(t - h, k)) / (2 * h);
      const Vec3 an = traj.evaluate(t, k + 1);
      EXPECT_LT((fd - an).norm(), 1e-5 * std::max(1.0, an.norm())) << "t " << t << " order " << k + 1;
    }
  }
}

TEST(MinSnap, CostGradientMatchesFiniteDifferences) {
  Rng rng(9);
  const Path w = randomWaypoints(rng, 7);
  const std::vector<double> t = randomTimes(rng, 6);
  std::vector<double> g;
  minSnapCostAndGradient(w, t, &g);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double h = 1e-6 * t[i];
    auto tp = t, tm = t;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (minSnapCostAndGradient(w, tp, nullptr) - minSnapCostAndGradient(w, tm, nullptr)) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i;
  }
}

TEST(MinSnap, TimeAllocationLowersTheObjectiveAndKeepsScale) {
  Rng rng(10);
  const Path w = randomWaypoints(rng, 12);
  std::vector<double> t0(11, 2.0);
  const TimeAllocation ta = allocateMinSnapTimes(w, t0, 100);
  EXPECT_GT(ta.iterations, 0);
  EXPECT_LT(ta.final_cost, ta.initial_cost);
  ASSERT_EQ(ta.durations_s.size(), t0.size());
  for (double d : ta.durations_s) EXPECT_GT(d, 0.0);
  // At the optimum of snap + rho sum T, scale optimality gives 7 snap = rho sum T.
  const double snap0 = minSnapCostAndGradient(w, t0, nullptr);
  const double rho = 7.0 * snap0 / 22.0;
  double sum = 0.0;
  for (double d : ta.durations_s) sum += d;
  const double snap = minSnapCostAndGradient(w, ta.durations_s, nullptr);
  EXPECT_NEAR(7.0 * snap, rho * sum, 0.05 * rho * sum);
}

TEST(MinSnap, BadInputsThrowNamingTheField) {
  const Path w{Vec3::Zero(), Vec3(1, 0, 0)};
  EXPECT_THROW(minSnapFixedTime({Vec3::Zero()}, {}), InvalidArgument);
  EXPECT_THROW(minSnapFixedTime(w, {1.0, 2.0}), InvalidArgument);
  try {
    minSnapFixedTime(w, {-1.0});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("durations_s[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace torrt
