#pragma once
// Trajectory: a piecewise polynomial p(t) in the world frame, plus a yaw rule. Sampled, it gives
// the desired state the controller tracks (paper eq. 5, FlatState). Depends on core only: the
// smoothers make it, the simulator flies it, io writes it.
//
// Each piece i covers [t_i, t_i + T_i] and stores p(t) = sum_k c_k tau^k with tau = t - t_i, so
// any derivative is exact (no finite differences). Pieces of different degrees may be mixed
// (degree 2 for a trapezoidal profile, 3 for a B-spline span, 7 for min-snap).
#include "torrt/core/types.hpp"
#include "torrt/trajectory/flat_state.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace torrt {

/// How the yaw reference is chosen.
enum class YawMode {
  FaceVelocity,  ///< psi = atan2(v_y, v_x); at rest, the direction of the first non-zero derivative
  Fixed,         ///< psi = fixed_yaw_rad, psi_dot = 0
};
std::string toString(YawMode mode);
/// Parses "velocity" / "fixed"; throws InvalidArgument naming `field` otherwise.
YawMode parseYawMode(const std::string& text, const std::string& field = "yaw-mode");

/// One polynomial piece: p(tau) = coeffs.col(k) * tau^k for tau in [0, duration_s].
struct PolyPiece {
  double duration_s = 0.0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> coeffs;  ///< column k = coefficient of tau^k
  int degree() const { return static_cast<int>(coeffs.cols()) - 1; }
  /// Derivative `order` at local time tau (tau is not clamped).
  Vec3 evaluate(double tau, int order) const;
};

class Trajectory {
 public:
  Trajectory() = default;
  /// Pieces must have positive finite durations (throws InvalidArgument otherwise).
  explicit Trajectory(std::vector<PolyPiece> pieces, YawMode yaw_mode = YawMode::FaceVelocity,
                      double fixed_yaw_rad = 0.0);

  bool empty() const { return pieces_.empty(); }
  double duration() const { return duration_s_; }
  std::size_t pieceCount() const { return pieces_.size(); }
  const std::vector<PolyPiece>& pieces() const { return pieces_; }
  double pieceStart(std::size_t i) const { return starts_s_[i]; }
  /// Index of the piece containing t (t clamped to [0, duration]; a joint belongs to the later piece).
  std::size_t pieceIndex(double t) const;

  /// Derivative `derivative_order` (0 position, 1 velocity, 2 acceleration, 3 jerk, 4 snap, ...)
  /// at time t, clamped to [0, duration]. Orders above a piece's degree give zero.
  Vec3 evaluate(double t, int derivative_order = 0) const;
  double yaw(double t) const;
  double yawRate(double t) const;
  /// The desired state at t (t_s = t; position and derivatives clamped as evaluate(), yaw in (-pi, pi]).
  FlatState sampleAt(double t) const;
  /// Samples at t = 0, dt, 2 dt, ... and always exactly at the end time (dt > 0).
  std::vector<FlatState> sample(double dt) const;

  YawMode yawMode() const { return yaw_mode_; }
  double fixedYaw() const { return fixed_yaw_rad_; }
  void setYaw(YawMode mode, double fixed_yaw_rad = 0.0);

  /// The same curve flown alpha times slower: q(t) = p(t / alpha), alpha > 0. Velocities scale by
  /// 1/alpha, accelerations by 1/alpha^2.
  Trajectory timeScaled(double alpha) const;
  /// Arc length [m] (Gauss-Legendre quadrature of the speed per piece, subdivided).
  double arcLength() const;
  /// The positions at the piece joints (start, every joint, end).
  Path jointPositions() const;

 private:
  std::vector<PolyPiece> pieces_;
  std::vector<double> starts_s_;
  double duration_s_ = 0.0;
  YawMode yaw_mode_ = YawMode::FaceVelocity;
  double fixed_yaw_rad_ = 0.0;
};

}  // namespace torrt
