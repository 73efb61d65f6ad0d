#include "common/report.hpp"

#include <cstdio>

namespace torrt::cli {

std::string analysisText(const MapAnalysis& a, const PointCloudMap& map) {
  char buf[1024];
  const Vec3 o = map.offset();
  std::snprintf(buf, sizeof buf,
                "map %s: %zu points (%zu non-finite, %zu duplicates dropped)\n"
                "  surface density %.2f +- %.2f pts/m^2 (%s), bbox density %.2f pts/m^2, %zu samples\n"
                "  NN spacing median %.3f m, p90 %.3f m, p99 %.3f m\n"
                "  StepSize %.3f m, safe distance %.3f m\n"
                "  C-space [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f] (ground %.2f m, top %.2f m)\n",
                map.source().c_str(), map.size(), map.cleaning().non_finite_dropped, map.cleaning().duplicates_dropped,
                a.density_ptsm2, a.density_std_ptsm2, toString(a.density_class).c_str(), a.bbox_density_ptsm2,
                a.samples, a.spacing.median_m, a.spacing.p90_m, a.spacing.p99_m, a.step_size_m, a.safe_distance_m,
                a.cspace.min_m.x() + o.x(), a.cspace.max_m.x() + o.x(), a.cspace.min_m.y() + o.y(),
                a.cspace.max_m.y() + o.y(), a.cspace.min_m.z() + o.z(), a.cspace.max_m.z() + o.z(),
                a.ground_z_m + o.z(), a.top_z_m + o.z());
  std::string text = buf;
  for (const auto& w : a.warnings) text += "  warning: " + w + "\n";
  return text;
}

}  // namespace torrt::cli
