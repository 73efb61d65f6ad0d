#include "torrt/collision/checker_options.hpp"

namespace torrt {

CheckerOptions checkerOptions(const MapAnalysis& analysis) {
  CheckerOptions options;
  options.safe_distance_m = analysis.safe_distance_m;
  options.map_kind = analysis.map_kind;
  options.cspace = analysis.cspace;
  return options;
}

}  // namespace torrt
