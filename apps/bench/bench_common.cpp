#include "bench/bench_common.hpp"

#include "common/outputs.hpp"

#include "torrt/smoothing/smoother.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <unistd.h>

namespace torrt::bench {

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

double residentBytes() {
  std::ifstream f("/proc/self/statm");
  double total = 0, resident = 0;
  if (!(f >> total >> resident)) return 0;
  return resident * 4096.0;
}

double positiveFlag(const cli::Args& args, const std::string& flag, double def) {
  const double v = args.num(flag, def);
  if (!(v > 0)) throw cli::UsageError("--" + flag + ": '" + args.str(flag) + "' must be > 0");
  return v;
}

int commitResults(BenchRun& run, const std::string& table_file, const std::string& table) {
  run.outputs.add(table_file, table);
  run.outputs.add(cli::out::kResultsJson, run.root.dump());
  run.outputs.commit();
  if (!run.quiet) std::cout << table;
  return cli::kExitOk;
}

Progress::Progress(std::size_t total, bool enabled)
    : total_(total), enabled_(enabled && total > 0), tty_(isatty(fileno(stderr)) != 0) {}

void Progress::step(const std::string& what) {
  ++done_;
  if (!enabled_) return;
  if (!tty_) {  // a log file: one line per 10 %
    if (done_ * 10 / total_ != (done_ - 1) * 10 / total_)
      std::fprintf(stderr, "%zu/%zu %s\n", done_, total_, what.c_str());
    return;
  }
  const int width = 30;
  const int filled = static_cast<int>(width * static_cast<double>(done_) / static_cast<double>(total_));
  std::string bar(static_cast<std::size_t>(filled), '=');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r[%s] %zu/%zu %-40.40s", bar.c_str(), done_, total_, what.c_str());
  if (done_ == total_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

double sampledMinClearance(const CollisionChecker& cc, const Path& path, double spacing_m) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m)));
    for (int k = 0; k <= n; ++k)
      best = std::min(best, cc.clearanceExact(path[i] + (path[i + 1] - path[i]) * (double(k) / n)));
  }
  return best;
}

bool certifiedPath(const CollisionChecker& cc, const Path& path) {
  return path.size() >= 2 && firstUncertifiedEdge(cc, path) < 0;
}

ShortcutPasses shortcutPasses(const Path& path, const CollisionChecker& cc, SmoothingOptions options,
                              std::uint64_t seed, int passes) {
  options.kind = SmootherKind::Shortcut;
  options.shortcut.seed = seed;
  options.shortcut.passes = passes;
  ShortcutPasses out;
  out.waypoints = path;
  const SmoothingResult sr = smoothPath(path, cc, options);
  if (!(sr.ok() || sr.status == SmoothingStatus::RepairFailed) || sr.waypoints.size() < 2) {
    out.first_error = toString(sr.status) + ": " + sr.message;
    return out;
  }
  out.waypoints = sr.waypoints;
  out.length_m = sr.length_after_m;
  return out;
}

void finishPath(const BenchContext& ctx, const CollisionChecker& cc, const Path& path, Run& run) {
  run.length_m = pathLength(path);
  run.certified = certifiedPath(cc, path);
  run.min_clearance_m = sampledMinClearance(cc, path, 0.25);
  if (ctx.smooth && run.certified) {
    SmoothingOptions so;
    if (ctx.shortcut_margin_m) so.shortcut.margin_m = *ctx.shortcut_margin_m;
    const ShortcutPasses sp = shortcutPasses(path, cc, so, run.seed, ctx.smooth_passes);
    if (std::isfinite(sp.length_m)) run.smoothed_m = sp.length_m;
  }
}

}  // namespace torrt::bench
