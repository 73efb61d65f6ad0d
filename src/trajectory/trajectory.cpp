#include "torrt/trajectory/trajectory.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace torrt {

namespace {

// Below these, a horizontal velocity (or derivative) is treated as zero when choosing a heading.
constexpr double kHeadingEps = 1e-9;
// Yaw rate is reported as 0 below this horizontal speed [m/s] (heading is undefined at rest).
constexpr double kYawRateMinSpeedMps = 1e-3;

}  // namespace

std::string toString(YawMode mode) { return mode == YawMode::Fixed ? "fixed" : "velocity"; }

YawMode parseYawMode(const std::string& text, const std::string& field) {
  if (text == "velocity") return YawMode::FaceVelocity;
  if (text == "fixed") return YawMode::Fixed;
  throw InvalidArgument(field + ": expected velocity|fixed, got '" + text + "'");
}

Vec3 PolyPiece::evaluate(double tau, int order) const {
  const int n = static_cast<int>(coeffs.cols());
  if (order < 0 || order >= n) return Vec3::Zero();
  // Horner on the differentiated polynomial: sum_{k>=order} k!/(k-order)! c_k tau^(k-order).
  Vec3 r = Vec3::Zero();
  for (int k = n - 1; k >= order; --k) {
    double f = 1.0;
    for (int j = 0; j < order; ++j) f *= static_cast<double>(k - j);
    r = r * tau + f * coeffs.col(k);
  }
  return r;
}

Trajectory::Trajectory(std::vector<PolyPiece> pieces, YawMode yaw_mode, double fixed_yaw_rad)
    : pieces_(std::move(pieces)), yaw_mode_(yaw_mode), fixed_yaw_rad_(fixed_yaw_rad) {
  starts_s_.reserve(pieces_.size());
  double t = 0.0;
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const double d = pieces_[i].duration_s;
    if (!(d > 0.0) || !std::isfinite(d)) {
      std::ostringstream os;
      os << "trajectory piece " << i << ": duration_s must be > 0 and finite, got " << d;
      throw InvalidArgument(os.str());
    }
    if (pieces_[i].coeffs.cols() < 1)
      throw InvalidArgument("trajectory piece " + std::to_string(i) + ": no coefficients");
    starts_s_.push_back(t);
    t += d;
  }
  duration_s_ = t;
}

std::size_t Trajectory::pieceIndex(double t) const {
  if (pieces_.empty()) return 0;
  const auto it = std::upper_bound(starts_s_.begin(), starts_s_.end(), t);
  if (it == starts_s_.begin()) return 0;
  return static_cast<std::size_t>(it - starts_s_.begin()) - 1;
}

Vec3 Trajectory::evaluate(double t, int derivative_order) const {
  if (pieces_.empty()) return Vec3::Zero();
  t = std::clamp(t, 0.0, duration_s_);
  const std::size_t i = pieceIndex(t);
  const double tau = std::clamp(t - starts_s_[i], 0.0, pieces_[i].duration_s);
  return pieces_[i].evaluate(tau, derivative_order);
}

double Trajectory::yaw(double t) const {
  if (yaw_mode_ == YawMode::Fixed || pieces_.empty()) return wrapAngle(fixed_yaw_rad_);
  t = std::clamp(t, 0.0, duration_s_);
  // At rest the heading is the direction the vehicle is about to move in: the first derivative of
  // order >= 1 with a non-zero horizontal part (Taylor: v(t+e) ~ p^(k)(t) e^(k-1)/(k-1)!). At the
  // very end there is no "after", so use the arrival direction, p^(k)(t) (-1)^(k-1).
  const bool at_end = t >= duration_s_;
  for (int k = 1; k <= 8; ++k) {
    const Vec3 d = evaluate(t, k);
    if (std::hypot(d.x(), d.y()) > kHeadingEps) {
      const double sign = (at_end && (k % 2 == 0)) ? -1.0 : 1.0;
      return std::atan2(sign * d.y(), sign * d.x());
    }
  }
  return wrapAngle(fixed_yaw_rad_);  // purely vertical motion: keep the configured heading
}

double Trajectory::yawRate(double t) const {
  if (yaw_mode_ == YawMode::Fixed || pieces_.empty()) return 0.0;
  const Vec3 v = evaluate(t, 1);
  const Vec3 a = evaluate(t, 2);
  const double s2 = v.x() * v.x() + v.y() * v.y();
  if (s2 < kYawRateMinSpeedMps * kYawRateMinSpeedMps) return 0.0;
  // d/dt atan2(v_y, v_x)
  return (v.x() * a.y() - v.y() * a.x()) / s2;
}

FlatState Trajectory::sampleAt(double t) const {
  FlatState s;
  s.t_s = t;
  s.p_w_m = evaluate(t, 0);
  s.v_w_mps = evaluate(t, 1);
  s.a_w_mps2 = evaluate(t, 2);
  s.yaw_rad = yaw(t);
  s.yaw_rate_radps = yawRate(t);
  return s;
}

std::vector<FlatState> Trajectory::sample(double dt) const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << "sample: dt must be > 0, got " << dt;
    throw InvalidArgument(os.str());
  }
  std::vector<FlatState> out;
  if (pieces_.empty()) return out;
  // t_k = k dt (multiplication, not accumulation: no drift); the end time is always included and
  // a sample closer than dt/1000 to it is replaced by it.
  const double n_real = duration_s_ / dt;
  const auto n = static_cast<std::size_t>(std::floor(n_real + 1e-9));
  out.reserve(n + 2);
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > duration_s_ - 1e-3 * dt) break;
    out.push_back(sampleAt(t));
  }
  out.push_back(sampleAt(duration_s_));
  return out;
}

void Trajectory::setYaw(YawMode mode, double fixed_yaw_rad) {
  yaw_mode_ = mode;
  fixed_yaw_rad_ = fixed_yaw_rad;
}

Trajectory Trajectory::timeScaled(double alpha) const {
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    std::ostringstream os;
    os << "timeScaled: alpha must be > 0, got " << alpha;
    throw InvalidArgument(os.str());
  }
  std::vector<PolyPiece> out = pieces_;
  for (auto& piece : out) {
    piece.duration_s *= alpha;
    double f = 1.0;
    for (int k = 0; k < piece.coeffs.cols(); ++k) {
      piece.coeffs.col(k) *= f;  // c_k tau^k with tau -> tau / alpha
      f /= alpha;
    }
  }
  return Trajectory(std::move(out), yaw_mode_, fixed_yaw_rad_);
}

double Trajectory::arcLength() const {
  // 5-point Gauss-Legendre on 16 sub-intervals per piece: exact for the smooth speeds here to far
  // below a millimetre on typical pieces.
  static const double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  constexpr int kSub = 16;
  double len = 0.0;
  for (const auto& piece : pieces_) {
    const double h = piece.duration_s / kSub;
    for (int s = 0; s < kSub; ++s) {
      const double mid = (s + 0.5) * h;
      for (int q = 0; q < 5; ++q) len += 0.5 * h * kW[q] * piece.evaluate(mid + 0.5 * h * kX[q], 1).norm();
    }
  }
  return len;
}

Path Trajectory::jointPositions() const {
  Path out;
  if (pieces_.empty()) return out;
  out.reserve(pieces_.size() + 1);
  for (const auto& piece : pieces_) out.push_back(piece.evaluate(0.0, 0));
  out.push_back(pieces_.back().evaluate(pieces_.back().duration_s, 0));
  return out;
}

}  // namespace torrt
