#include "torrt/smoothing/shortcut.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <cmath>
#include <sstream>

namespace torrt {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Point at arc length s along the polyline; `seg` receives the segment index.
Vec3 pointAt(const Path& path, const std::vector<double>& cum, double s, std::size_t& seg) {
  const auto it = std::upper_bound(cum.begin(), cum.end(), s);
  seg = std::min<std::size_t>(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cum.begin() - 1, 0)),
                              path.size() - 2);
  const double len = cum[seg + 1] - cum[seg];
  const double f = len > 0.0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
  return path[seg] + f * (path[seg + 1] - path[seg]);
}

// Drops repeated points and vertices on a straight line between their neighbours.
Path simplify(const Path& path) {
  Path out;
  for (const Vec3& p : path)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  if (out.size() < 3) return out;
  Path res{out.front()};
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    const Vec3 a = out[i] - res.back(), b = out[i + 1] - out[i];
    if (a.cross(b).norm() > 1e-9 * a.norm() * b.norm() || a.dot(b) < 0.0) res.push_back(out[i]);
  }
  res.push_back(out.back());
  return res;
}

}  // namespace

Path densifyPath(const Path& path, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw InvalidArgument("densify spacing_m must be > 0, got " + num(spacing_m));
  Path out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 d = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing_m - 1e-9)));
    for (int k = 1; k <= n; ++k) out.push_back(path[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

void ShortcutOptions::validate() const {
  if (!std::isfinite(densify_spacing_m) || densify_spacing_m < 0.0)
    throw InvalidArgument("shortcut densify_spacing_m: must be >= 0 (0 = auto), got " + num(densify_spacing_m));
  if (!std::isfinite(margin_m)) throw InvalidArgument("shortcut margin_m: must be finite, got " + num(margin_m));
  if (random_iterations < 0)
    throw InvalidArgument("shortcut random_iterations: must be >= 0, got " + std::to_string(random_iterations));
  if (passes < 1 || passes > 100)
    throw InvalidArgument("shortcut passes: must be in [1, 100], got " + std::to_string(passes));
}

namespace {

ShortcutResult shortcutPass(const Path& path, const CollisionChecker& checker, const ShortcutOptions& options) {
  ShortcutResult res;
  res.length_before_m = pathLength(path);
  if (path.size() < 3) {
    res.path = simplify(path);
    res.length_after_m = pathLength(res.path);
    return res;
  }
  const double s = checker.safeDistance();
  const double spacing = options.densify_spacing_m > 0.0 ? options.densify_spacing_m : s;
  const double margin = options.margin_m >= 0.0 ? options.margin_m : 0.25 * s;
  const CollisionChecker strict = checker.inflated(margin);
  auto visible = [&](const Vec3& a, const Vec3& b) {
    ++res.segment_checks;
    return strict.checkSegment(a, b).free;
  };

  // Greedy farthest-visible: from vertex i, scan forward and keep the farthest vertex reachable by
  // a certified straight segment; give up after kMaxMisses blocked candidates in a row (visibility
  // along a path is not monotone, but long runs of misses mean the path turned away).
  constexpr std::size_t kMaxMisses = 6;
  auto greedyPass = [&](const Path& pts) {
    Path out{pts.front()};
    std::size_t i = 0;
    while (i + 1 < pts.size()) {
      std::size_t best = i + 1, misses = 0;
      for (std::size_t j = i + 2; j < pts.size(); ++j) {
        if (visible(pts[i], pts[j])) {
          best = j;
          misses = 0;
        } else if (++misses > kMaxMisses) {
          break;
        }
      }
      if (best > i + 1) ++res.greedy_shortcuts;
      out.push_back(pts[best]);
      i = best;
    }
    return simplify(out);
  };
  Path cur = greedyPass(densifyPath(path, spacing));

  // Randomised shortcuts between two uniformly drawn points of the path (seeded, deterministic).
  Rng rng(options.seed);
  for (int it = 0; it < options.random_iterations && cur.size() >= 3; ++it) {
    std::vector<double> cum(cur.size(), 0.0);
    for (std::size_t k = 1; k < cur.size(); ++k) cum[k] = cum[k - 1] + (cur[k] - cur[k - 1]).norm();
    double s1 = rng.uniform(0.0, cum.back()), s2 = rng.uniform(0.0, cum.back());
    if (s1 > s2) std::swap(s1, s2);
    std::size_t a = 0, b = 0;
    const Vec3 p1 = pointAt(cur, cum, s1, a);
    const Vec3 p2 = pointAt(cur, cum, s2, b);
    if (b <= a) continue;  // same segment: nothing to gain
    const double old_len = s2 - s1;
    if ((p2 - p1).norm() >= old_len - 1e-6) continue;
    if (!visible(p1, p2)) continue;
    Path next(cur.begin(), cur.begin() + static_cast<std::ptrdiff_t>(a) + 1);
    next.push_back(p1);
    next.push_back(p2);
    next.insert(next.end(), cur.begin() + static_cast<std::ptrdiff_t>(b) + 1, cur.end());
    cur = simplify(next);
    ++res.random_shortcuts;
  }
  // The random pass leaves vertices a later shortcut made redundant: one more greedy pass over
  // the vertices only (few, so cheap).
  if (cur.size() >= 3) cur = greedyPass(cur);
  res.path = std::move(cur);
  res.length_after_m = pathLength(res.path);
  return res;
}

}  // namespace

ShortcutResult shortcutPath(const Path& path, const CollisionChecker& checker, const ShortcutOptions& options) {
  options.validate();
  ShortcutResult res;
  res.path = path;
  res.length_before_m = pathLength(path);
  res.length_after_m = res.length_before_m;
  ShortcutOptions pass = options;
  for (int k = 0; k < options.passes; ++k) {
    pass.seed = options.seed + static_cast<std::uint64_t>(k);
    const ShortcutResult r = shortcutPass(res.path, checker, pass);
    res.path = r.path;
    res.length_after_m = r.length_after_m;
    res.greedy_shortcuts += r.greedy_shortcuts;
    res.random_shortcuts += r.random_shortcuts;
    res.segment_checks += r.segment_checks;
    ++res.passes;
    if (!(r.length_after_m < r.length_before_m * (1.0 - 1e-3))) break;
  }
  return res;
}

}  // namespace torrt
