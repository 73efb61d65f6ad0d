#include "torrt/sim/disturbance.hpp"

#include "torrt/core/error.hpp"

#include <cmath>
#include <string>

namespace torrt {

namespace {

void requireNonNegative(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw InvalidArgument(std::string("DisturbanceOptions: ") + field + " must be >= 0 and finite, got " +
                          std::to_string(v));
}

// Distinct, fixed stream tags so gusts and noise never share random numbers.
constexpr std::uint64_t kGustStream = 0x6775737473ULL;   // "gusts"
constexpr std::uint64_t kNoiseStream = 0x6e6f697365ULL;  // "noise"

}  // namespace

bool DisturbanceOptions::any() const {
  return !wind_w_mps.isZero(0.0) || gust_intensity_mps > 0.0 || controller_mass_ratio != 1.0 ||
         controller_inertia_ratio != 1.0 || position_noise_m > 0.0 || velocity_noise_mps > 0.0 ||
         attitude_noise_rad > 0.0 || rate_noise_radps > 0.0;
}

void DisturbanceOptions::validate() const {
  if (!wind_w_mps.allFinite()) throw InvalidArgument("DisturbanceOptions: wind_w_mps must be finite");
  requireNonNegative(gust_intensity_mps, "gust_intensity_mps");
  if (!(gust_time_constant_s > 0.0) || !std::isfinite(gust_time_constant_s))
    throw InvalidArgument("DisturbanceOptions: gust_time_constant_s must be positive, got " +
                          std::to_string(gust_time_constant_s));
  if (!(gust_sample_period_s > 0.0) || !std::isfinite(gust_sample_period_s))
    throw InvalidArgument("DisturbanceOptions: gust_sample_period_s must be positive, got " +
                          std::to_string(gust_sample_period_s));
  if (!(controller_mass_ratio > 0.0) || !std::isfinite(controller_mass_ratio))
    throw InvalidArgument("DisturbanceOptions: controller_mass_ratio must be positive, got " +
                          std::to_string(controller_mass_ratio));
  if (!(controller_inertia_ratio > 0.0) || !std::isfinite(controller_inertia_ratio))
    throw InvalidArgument("DisturbanceOptions: controller_inertia_ratio must be positive, got " +
                          std::to_string(controller_inertia_ratio));
  requireNonNegative(position_noise_m, "position_noise_m");
  requireNonNegative(velocity_noise_mps, "velocity_noise_mps");
  requireNonNegative(attitude_noise_rad, "attitude_noise_rad");
  requireNonNegative(rate_noise_radps, "rate_noise_radps");
}

GustModel::GustModel(const DisturbanceOptions& options, double dt_s)
    : mean_(options.wind_w_mps),
      sigma_(options.gust_intensity_mps),
      decay_(std::exp(-dt_s / options.gust_time_constant_s)),
      drive_(options.gust_intensity_mps * std::sqrt(1.0 - decay_ * decay_)),
      rng_(options.seed ^ kGustStream) {}

Vec3 GustModel::next() {
  const Vec3 out = mean_ + gust_;
  if (sigma_ > 0.0) {
    for (int i = 0; i < 3; ++i) gust_[i] = decay_ * gust_[i] + drive_ * rng_.normal();
  }
  return out;
}

StateNoise::StateNoise(const DisturbanceOptions& options) : options_(options), rng_(options.seed ^ kNoiseStream) {}

QuadState StateNoise::apply(const QuadState& x) {
  QuadState y = x;
  const auto noise3 = [this](double sigma) {
    if (sigma <= 0.0) return Vec3(Vec3::Zero());
    const double a = rng_.normal(), b = rng_.normal(), c = rng_.normal();
    return Vec3(sigma * a, sigma * b, sigma * c);
  };
  y.p_w_m += noise3(options_.position_noise_m);
  y.v_w_mps += noise3(options_.velocity_noise_mps);
  const Vec3 d_att = noise3(options_.attitude_noise_rad);
  if (!d_att.isZero(0.0)) {
    const double angle = d_att.norm();
    y.q_wb = (x.q_wb * Eigen::Quaterniond(Eigen::AngleAxisd(angle, d_att / angle))).normalized();
  }
  y.omega_b_radps += noise3(options_.rate_noise_radps);
  return y;
}

QuadrotorParams mismatchedModel(const QuadrotorParams& plant, const DisturbanceOptions& options) {
  QuadrotorParams m = plant;
  m.mass_kg *= options.controller_mass_ratio;
  m.inertia_kgm2 *= options.controller_inertia_ratio;
  return m;
}

}  // namespace torrt
