#pragma once
// Disturbances for the closed-loop simulation. All off by default; all random parts are drawn
// from torrt::Rng streams seeded from `seed`, so a seed reproduces a flight exactly.
#include "torrt/core/rng.hpp"
#include "torrt/core/types.hpp"
#include "torrt/dynamics/quadrotor.hpp"

#include <cstdint>

namespace torrt {

struct DisturbanceOptions {
  Vec3 wind_w_mps{Vec3::Zero()};  ///< constant wind (acts through the linear drag of the plant)
  /// Gusts: per world axis a first-order Gauss-Markov process with this standard deviation
  /// (the first-order Dryden form, sigma sqrt(2 tau / pi) / (1 + tau s)), sampled every
  /// gust_sample_period_s and linear in between (the wind stays continuous). 0 = no gusts.
  double gust_intensity_mps = 0.0;
  double gust_time_constant_s = 1.0;  ///< tau = L / V of the Dryden filter (L ~ 5 m at 5 m/s)
  /// Gust sample period, rounded to a whole number of controller periods (at least one). 20 Hz
  /// resolves the filter (corner 1 / (2 pi tau) = 0.16 Hz at tau = 1 s); between samples the
  /// wind is linear, so it stays continuous.
  double gust_sample_period_s = 0.05;
  /// Model mismatch: the controller believes mass and inertia are `ratio` times the plant's.
  double controller_mass_ratio = 1.0;
  double controller_inertia_ratio = 1.0;
  /// Zero-mean Gaussian noise added to the state the controller sees (not to the plant).
  double position_noise_m = 0.0;
  double velocity_noise_mps = 0.0;
  double attitude_noise_rad = 0.0;  ///< small rotation about a random axis (per Euler component)
  double rate_noise_radps = 0.0;
  std::uint64_t seed = 1;

  bool any() const;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

/// Seeded gust generator: exact discretisation of the first-order Dryden filter at step dt,
/// g_{k+1} = e^{-dt/tau} g_k + sigma sqrt(1 - e^{-2 dt/tau}) n_k (stationary std sigma; starts at 0
/// so every flight begins in the mean wind).
class GustModel {
 public:
  GustModel(const DisturbanceOptions& options, double dt_s);
  /// The wind for the next period: mean + gust.
  Vec3 next();

 private:
  Vec3 mean_;
  double sigma_, decay_, drive_;
  Vec3 gust_{Vec3::Zero()};
  Rng rng_;
};

/// Adds the configured sensor noise to a state (the plant state is never changed).
class StateNoise {
 public:
  explicit StateNoise(const DisturbanceOptions& options);
  QuadState apply(const QuadState& x);

 private:
  DisturbanceOptions options_;
  Rng rng_;
};

/// The controller's belief about the plant under the configured mismatch.
QuadrotorParams mismatchedModel(const QuadrotorParams& plant, const DisturbanceOptions& options);

}  // namespace torrt
