#include "torrt/sim/reference.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace torrt {

namespace {

// The state at rest at its position and heading, stamped t_s.
FlatState hold(FlatState s, double t_s) {
  s.t_s = t_s;
  s.v_w_mps.setZero();
  s.a_w_mps2.setZero();
  s.yaw_rate_radps = 0.0;
  return s;
}

}  // namespace

SampledTrajectory::SampledTrajectory(std::vector<FlatState> samples) : samples_(std::move(samples)) {
  if (samples_.empty()) throw InvalidArgument("SampledTrajectory: no samples");
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (!samples_[i].allFinite())
      throw InvalidArgument("SampledTrajectory: sample " + std::to_string(i) + " has a non-finite value");
    if (i > 0 && !(samples_[i].t_s > samples_[i - 1].t_s))
      throw InvalidArgument("SampledTrajectory: time not increasing at sample " + std::to_string(i));
  }
}

FlatState SampledTrajectory::evaluate(double t_s) const {
  if (samples_.size() == 1 || t_s < samples_.front().t_s) return hold(samples_.front(), t_s);
  if (t_s >= samples_.back().t_s) return hold(samples_.back(), t_s);
  const auto it =
      std::upper_bound(samples_.begin(), samples_.end(), t_s, [](double t, const FlatState& s) { return t < s.t_s; });
  const FlatState& b = *it;
  const FlatState& a = *(it - 1);
  const double h = b.t_s - a.t_s;
  const double s = (t_s - a.t_s) / h;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and derivatives (with respect to s).
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  FlatState out;
  out.t_s = t_s;
  out.p_w_m = h00 * a.p_w_m + h10 * h * a.v_w_mps + h01 * b.p_w_m + h11 * h * b.v_w_mps;
  out.v_w_mps = (d00 * a.p_w_m + d10 * h * a.v_w_mps + d01 * b.p_w_m + d11 * h * b.v_w_mps) / h;
  out.a_w_mps2 = (1.0 - s) * a.a_w_mps2 + s * b.a_w_mps2;
  const double yaw_b = a.yaw_rad + wrapAngle(b.yaw_rad - a.yaw_rad);
  out.yaw_rad = wrapAngle(h00 * a.yaw_rad + h10 * h * a.yaw_rate_radps + h01 * yaw_b + h11 * h * b.yaw_rate_radps);
  out.yaw_rate_radps = (d00 * a.yaw_rad + d10 * h * a.yaw_rate_radps + d01 * yaw_b + d11 * h * b.yaw_rate_radps) / h;
  return out;
}

FunctionTrajectory::FunctionTrajectory(std::function<FlatState(double)> f, double start_s, double end_s)
    : f_(std::move(f)), start_s_(start_s), end_s_(end_s) {
  if (!f_) throw InvalidArgument("FunctionTrajectory: function must be callable");
  if (!(end_s_ >= start_s_)) throw InvalidArgument("FunctionTrajectory: end_s must be >= start_s");
}

FlatState FunctionTrajectory::evaluate(double t_s) const {
  if (t_s < start_s_) return hold(f_(start_s_), t_s);
  if (t_s > end_s_) return hold(f_(end_s_), t_s);
  FlatState s = f_(t_s);
  s.t_s = t_s;
  return s;
}

PolynomialReference::PolynomialReference(Trajectory trajectory) : trajectory_(std::move(trajectory)) {
  if (trajectory_.empty()) throw InvalidArgument("PolynomialReference: empty trajectory");
}

FlatState PolynomialReference::evaluate(double t_s) const {
  const FlatState s = trajectory_.sampleAt(t_s);
  if (t_s < 0.0 || t_s > trajectory_.duration()) return hold(s, t_s);
  return s;
}

}  // namespace torrt
