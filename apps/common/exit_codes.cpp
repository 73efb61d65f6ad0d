#include "common/exit_codes.hpp"

#include <cstdio>

namespace torrt::cli {

const std::vector<ExitCodeInfo>& exitCodes() {
  static const std::vector<ExitCodeInfo> table = {
      {kExitOk, "ok", "success", false},
      {kExitInternal, "internal_error", "internal error (a bug: please report)", false},
      {kExitUsage, "usage_error",
       "bad arguments: unknown flag, bad number, out-of-range option, start/goal outside the C-space, in collision or "
       "equal",
       false},
      {kExitFile, "file_error", "map, config or trajectory file missing, unreadable, malformed or truncated", false},
      {kExitNoResult, "no_result",
       "no result: no path within the budget, no feasible trajectory, or the simulation failed (diverged, "
       "integrator failure)",
       false},
      {kExitMapUnusable, "map_unusable",
       "map unusable: surface density at or below the bound, or a ceiling below the floor", false},
      {kExitOutOfMemory, "out_of_memory", "out of memory (the input needs more memory than the process could get)",
       false},
      {kExitMarginViolated, "margin_violated",
       "the flown path came closer to the map than the safe distance S (torrt_fly --map)", false},
      {kExitCollided, "collided",
       "the flown path came closer to the map than the vehicle's body radius (torrt_fly --map)", false},
      {kExitOutsideKnownMap, "outside_known_map",
       "the flight left the scanned map's footprint, where nothing is known (torrt_fly --map)", false},
      {kExitBatteryExhausted, "battery_exhausted", "the flight needs more energy than --battery-wh (torrt_fly)", false},
      {kExitRetryLimit, "retry_limit",
       "the flight check reached its limit: a flight in the wind envelope misses S and no larger margin could be "
       "certified (torrt_plan --wind-envelope; the outputs are written, plan.json flight_check says why)",
       false},
  };
  return table;
}

std::string exitCodesHelp() {
  std::string out = "exit codes:\n";
  char buf[64];
  for (const auto& e : exitCodes()) {
    std::snprintf(buf, sizeof buf, "  %-3d %-18s ", static_cast<int>(e.code), e.name);
    out += buf;
    out += e.meaning;
    out += "\n";
  }
  return out;
}

}  // namespace torrt::cli
