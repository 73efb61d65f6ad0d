#pragma once
// A small, fast, portable RNG (xoshiro256++ seeded through splitmix64). Unlike std::uniform_*
// distributions its outputs are the same bytes on every standard library, so a seed reproduces
// a result everywhere. No global state: every planner owns one.
#include "torrt/core/types.hpp"

#include <cstdint>

namespace torrt {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : s_) s = splitmix64(x);
  }

  std::uint64_t nextU64() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) for n > 0 (Lemire's multiply-shift; bias < 2^-32 for n < 2^32).
  std::uint64_t below(std::uint64_t n) {
    __extension__ using U128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<U128>(nextU64()) * n) >> 64);
  }
  /// Standard normal (Box-Muller, one value per call; deterministic).
  double normal();

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4]{};
};

/// A point uniform in the box. The coordinates are drawn z, then y, then x, in sequence (the
/// order GCC evaluates `Vec3(uniform(x), uniform(y), uniform(z))`, whose argument order C++
/// leaves open): a seed gives the same points under every compiler.
inline Vec3 uniformIn(Rng& rng, const Aabb& box) {
  const double z = rng.uniform(box.min_m.z(), box.max_m.z());
  const double y = rng.uniform(box.min_m.y(), box.max_m.y());
  const double x = rng.uniform(box.min_m.x(), box.max_m.x());
  return Vec3(x, y, z);
}

/// A vector of three draws in x, y, z order, each uniform in [lo_i, hi_i). (Never write
/// `Vec3(rng.uniform(..), rng.uniform(..), ..)`: C++ leaves the order of those draws open.)
inline Vec3 uniformVec(Rng& rng, const Vec3& lo, const Vec3& hi) {
  const double x = rng.uniform(lo.x(), hi.x());
  const double y = rng.uniform(lo.y(), hi.y());
  const double z = rng.uniform(lo.z(), hi.z());
  return Vec3(x, y, z);
}

/// Three standard normal draws in x, y, z order.
inline Vec3 normalVec(Rng& rng) {
  const double x = rng.normal();
  const double y = rng.normal();
  const double z = rng.normal();
  return Vec3(x, y, z);
}

}  // namespace torrt
