#include "torrt/core/types.hpp"
#include "torrt/core/rng.hpp"

#include <cmath>
#include <cstdio>

namespace torrt {

double pathLength(const Path& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::string formatVec(const Vec3& v) {
  // To the millimetre, trailing zeros dropped: survey coordinates (447419.3, 5403390.25) keep
  // every digit a user typed, where %g would round them to six significant figures.
  std::string out;
  for (int i = 0; i < 3; ++i) {
    char buf[64];
    if (std::isfinite(v[i]) && std::fabs(v[i]) < 1e15) {
      std::snprintf(buf, sizeof buf, "%.3f", v[i]);
      std::string t = buf;
      while (t.back() == '0') t.pop_back();
      if (t.back() == '.') t.pop_back();
      if (t == "-0") t = "0";
      out += t;
    } else {
      std::snprintf(buf, sizeof buf, "%g", v[i]);
      out += buf;
    }
    if (i < 2) out += ",";
  }
  return out;
}

double Rng::normal() {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace torrt
