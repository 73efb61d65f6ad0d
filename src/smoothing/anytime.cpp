#include "torrt/smoothing/anytime.hpp"

#include "torrt/core/error.hpp"
#include "torrt/smoothing/shortcut.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace torrt {

void AnytimeOptions::validate() const {
  if (!std::isfinite(time_s) || !(time_s > 0.0))
    throw InvalidArgument("time_s: " + std::to_string(time_s) + " must be > 0");
  if (shortcut_passes < 1 || shortcut_passes > 100)
    throw InvalidArgument("shortcut_passes: " + std::to_string(shortcut_passes) + " must be in [1, 100]");
  if (random_iterations < 0)
    throw InvalidArgument("random_iterations: " + std::to_string(random_iterations) + " must be >= 0");
}

namespace {
bool certified(const CollisionChecker& cc, const Path& p) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (!cc.checkSegment(p[i], p[i + 1]).free) return false;
  return p.size() >= 2;
}
}  // namespace

AnytimeResult shortenAnytime(const CheckerPtr& checker, const RrtOptions& rrt, const PlanResult& first,
                             const AnytimeOptions& options) {
  options.validate();
  if (!checker) throw InvalidArgument("checker: null");
  if (!first.solved() || first.path.size() < 2) throw InvalidArgument("first: not a solved result");
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  AnytimeResult out;
  out.path = first.path;
  out.first_length_m = out.final_length_m = pathLength(first.path);
  const Vec3 start = first.path.front(), goal = first.path.back();
  auto consider = [&](const Path& p, std::uint64_t seed) {
    ShortcutOptions so;
    so.margin_m = 0.0;  // the certified S is the margin; the smoother keeps its own on top
    so.random_iterations = options.random_iterations;
    so.passes = options.shortcut_passes;
    so.seed = seed;
    const ShortcutResult sr = shortcutPath(p, *checker, so);
    const Path& cand = sr.path.size() >= 2 ? sr.path : p;
    const double len = pathLength(cand);
    if (len < out.final_length_m - 1e-9 && certified(*checker, cand)) {
      out.path = cand;
      out.final_length_m = len;
      out.final_found_s = since();
      ++out.improvements;
    }
  };
  consider(first.path, rrt.seed);
  for (std::size_t k = 1; options.max_rounds == 0 || k <= options.max_rounds; ++k) {
    const double left = options.time_s - since();
    if (left <= 0) break;
    RrtOptions ro = rrt;
    ro.bidirectional = true;
    ro.goal_tree_after = 0;
    ro.seed = rrt.seed + 1000003ULL * k;
    ro.max_time_s = left;
    ++out.rounds;
    const PlanResult r = TargetRrt(checker, ro).solve(start, goal);
    if (!r.solved() || since() > options.time_s) continue;
    consider(r.path, ro.seed);
  }
  return out;
}

}  // namespace torrt
