#include "torrt/sim/reference.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace torrt {

namespace {

TraState hold(TraState s) {
  s.v_w_mps.setZero();
  s.a_w_mps2.setZero();
  s.yaw_rate_radps = 0.0;
  return s;
}

bool finite(const TraState& s) {
  return s.p_w_m.allFinite() && s.v_w_mps.allFinite() && s.a_w_mps2.allFinite() && std::isfinite(s.yaw_rad) &&
         std::isfinite(s.yaw_rate_radps);
}

}  // namespace

SampledTrajectory::SampledTrajectory(std::vector<ReferenceSample> samples) : samples_(std::move(samples)) {
  if (samples_.empty()) throw InvalidArgument("SampledTrajectory: no samples");
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (!std::isfinite(samples_[i].t_s) || !finite(samples_[i].state))
      throw InvalidArgument("SampledTrajectory: sample " + std::to_string(i) + " has a non-finite value");
    if (i > 0 && !(samples_[i].t_s > samples_[i - 1].t_s))
      throw InvalidArgument("SampledTrajectory: time not increasing at sample " + std::to_string(i));
  }
}

TraState SampledTrajectory::evaluate(double t_s) const {
  if (samples_.size() == 1 || t_s < samples_.front().t_s) return hold(samples_.front().state);
  if (t_s >= samples_.back().t_s) return hold(samples_.back().state);
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                   [](double t, const ReferenceSample& s) { return t < s.t_s; });
  const ReferenceSample& b = *it;
  const ReferenceSample& a = *(it - 1);
  const double h = b.t_s - a.t_s;
  const double s = (t_s - a.t_s) / h;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and derivatives (with respect to s).
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  TraState out;
  out.p_w_m = h00 * a.state.p_w_m + h10 * h * a.state.v_w_mps + h01 * b.state.p_w_m + h11 * h * b.state.v_w_mps;
  out.v_w_mps = (d00 * a.state.p_w_m + d10 * h * a.state.v_w_mps + d01 * b.state.p_w_m + d11 * h * b.state.v_w_mps) / h;
  out.a_w_mps2 = (1.0 - s) * a.state.a_w_mps2 + s * b.state.a_w_mps2;
  const double yaw_b = a.state.yaw_rad + wrapAngle(b.state.yaw_rad - a.state.yaw_rad);
  out.yaw_rad = wrapAngle(h00 * a.state.yaw_rad + h10 * h * a.state.yaw_rate_radps + h01 * yaw_b +
                          h11 * h * b.state.yaw_rate_radps);
  out.yaw_rate_radps =
      (d00 * a.state.yaw_rad + d10 * h * a.state.yaw_rate_radps + d01 * yaw_b + d11 * h * b.state.yaw_rate_radps) / h;
  return out;
}

FunctionTrajectory::FunctionTrajectory(std::function<TraState(double)> f, double start_s, double end_s)
    : f_(std::move(f)), start_s_(start_s), end_s_(end_s) {
  if (!f_) throw InvalidArgument("FunctionTrajectory: function must be callable");
  if (!(end_s_ >= start_s_)) throw InvalidArgument("FunctionTrajectory: end_s must be >= start_s");
}

TraState FunctionTrajectory::evaluate(double t_s) const {
  if (t_s < start_s_) return hold(f_(start_s_));
  if (t_s > end_s_) return hold(f_(end_s_));
  return f_(t_s);
}

PolynomialReference::PolynomialReference(Trajectory trajectory) : trajectory_(std::move(trajectory)) {
  if (trajectory_.empty()) throw InvalidArgument("PolynomialReference: empty trajectory");
}

TraState PolynomialReference::evaluate(double t_s) const {
  const TrajectorySample s = trajectory_.sampleAt(t_s);
  TraState out;
  out.p_w_m = s.p;
  out.v_w_mps = s.v;
  out.a_w_mps2 = s.a;
  out.yaw_rad = s.yaw_rad;
  out.yaw_rate_radps = s.yaw_rate_radps;
  if (t_s < 0.0 || t_s > trajectory_.duration()) return hold(out);
  return out;
}

}  // namespace torrt
