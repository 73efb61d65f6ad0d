#pragma once
// torrt_bench's shared pieces: formatting, the progress bar, one benchmark run's record, and the
// post-processing every planner's path gets (certification, clearance, shortcut passes).
#include "common/cli.hpp"

#include "torrt/core/stats.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/torrt.hpp"

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace torrt::bench {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t0) { return cli::secondsSince(t0); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// "%.<digits>g"; "" for a non-finite value (an empty CSV cell).
std::string fmt(double v, int digits = 4);
/// Comma-separated items, empty ones dropped.
std::vector<std::string> splitList(const std::string& s);
std::string lower(std::string s);
/// Resident set size [bytes] from /proc/self/statm (0 where unavailable).
double residentBytes();
/// A positive number flag, or UsageError naming it.
double positiveFlag(const cli::Args& args, const std::string& flag, double def);

/// A progress bar on stderr (one line per 10 % when stderr is not a terminal).
class Progress {
 public:
  Progress(std::size_t total, bool enabled);
  void step(const std::string& what);

 private:
  std::size_t total_, done_ = 0;
  bool enabled_, tty_;
};

/// One torrt_bench invocation: its arguments, its output files and results.json's root object.
struct BenchRun {
  const cli::Args& args;
  std::uint64_t seed = 1;
  bool quiet = false;
  OutputSet& outputs;
  Json& root;
};

/// The end of a comparison: adds `table` as `table_file` and results.json, writes every output,
/// prints the table unless quiet. Returns kExitOk.
int commitResults(BenchRun& run, const std::string& table_file, const std::string& table);

/// What every planner run of the comparison shares.
struct BenchContext {
  MapPtr map;
  double step_size_m = 5, safe_distance_m = 3, resolution = 0.01, max_time_s = 2;
  bool smooth = false;
  std::optional<double> shortcut_margin_m;  // unset: the smoother's default (0.25 S)
  int smooth_passes = 3;
  std::uint64_t seed = 1;
};

/// One planner run on one query.
struct Run {
  std::string set, planner;
  std::size_t query = 0;
  std::uint64_t seed = 0;
  bool solved = false;     // the planner reported an exact solution
  bool certified = false;  // re-verified by torrt's certified checker (every edge)
  double time_s = kNaN;
  double length_m = kNaN, reference_m = kNaN;
  double simplified_m = kNaN;  // OMPL's PathSimplifier (OMPL planners only)
  bool simplified_certified = false;
  double smoothed_m = kNaN;       // smoothPath(Shortcut) on the certified path
  double min_clearance_m = kNaN;  // sampled every 0.25 m with clearanceExact (certified checker)
  std::uint64_t queries = 0;      // clearance / kd-tree distance evaluations
  std::size_t tree_size = 0;
  std::string status;
};

/// Clearance along the polyline every spacing_m (tightest bound of the backend).
double sampledMinClearance(const CollisionChecker& cc, const Path& path, double spacing_m);

/// A path of at least two points whose every edge checkSegment certifies (firstUncertifiedEdge):
/// the test torrt_plan re-runs before writing. A single point is no path here.
bool certifiedPath(const CollisionChecker& cc, const Path& path);

/// The shortcut smoother (SmootherKind::Shortcut) with `passes` passes from `seed`: the
/// library's multi-pass shortcut (pass k uses seed + k, each on the last one's waypoints, until a
/// pass shortens the path by <= 0.1 %).
struct ShortcutPasses {
  Path waypoints;           // the smoothed waypoints (the input if smoothing failed)
  double length_m = kNaN;   // their length; NaN if smoothing failed
  std::string first_error;  // "status: message" when smoothing failed
};
ShortcutPasses shortcutPasses(const Path& path, const CollisionChecker& cc, SmoothingOptions options,
                              std::uint64_t seed, int passes);

/// Length, certification and clearance of a planner's path, and with ctx.smooth its shortcut
/// length.
void finishPath(const BenchContext& ctx, const CollisionChecker& cc, const Path& path, Run& run);

}  // namespace torrt::bench
