#include "common/report.hpp"

#include <cstdio>

namespace torrt::cli {

Json vecJson(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json aabbJson(const Aabb& box, const Vec3& offset) {
  return Json::object().set("min_m", vecJson(box.min_m + offset)).set("max_m", vecJson(box.max_m + offset));
}

Json mapJson(const PointCloudMap& map, MapKind kind, const std::string& format) {
  const auto& c = map.cleaning();
  Json j = Json::object();
  j.set("source", map.source());
  j.set("format", format);
  j.set("kind", toString(kind));
  j.set("points", map.size());
  j.set("offset_m", vecJson(map.offset()));
  j.set("bounds", aabbJson(map.bounds(), map.offset()));
  j.set("cleaning", Json::object()
                        .set("points_read", c.points_read)
                        .set("non_finite_dropped", c.non_finite_dropped)
                        .set("duplicates_dropped", c.duplicates_dropped)
                        .set("outliers_dropped", c.outliers_dropped)
                        .set("voxel_merged", c.voxel_merged)
                        .set("points_kept", c.points_kept));
  return j;
}

Json analysisJson(const MapAnalysis& a, const Vec3& offset) {
  Json j = Json::object();
  j.set("ok", a.ok);
  if (!a.ok) j.set("failure", a.failure);
  j.set("points", a.points);
  j.set("samples", a.samples);
  j.set("seed", a.seed);
  j.set("surface_density_ptsm2", a.density_ptsm2);
  j.set("surface_density_std_ptsm2", a.density_std_ptsm2);
  j.set("bbox_density_ptsm2", a.bbox_density_ptsm2);
  j.set("density_class", toString(a.density_class));
  j.set("nn_spacing_m", Json::object()
                            .set("min", a.spacing.min_m)
                            .set("median", a.spacing.median_m)
                            .set("mean", a.spacing.mean_m)
                            .set("p90", a.spacing.p90_m)
                            .set("p99", a.spacing.p99_m)
                            .set("max", a.spacing.max_m));
  j.set("step_size_m", a.step_size_m);
  j.set("safe_distance_m", a.safe_distance_m);
  j.set("ground_z_m", a.ground_z_m + offset.z());
  j.set("top_z_m", a.top_z_m + offset.z());
  j.set("cspace", aabbJson(a.cspace, offset));
  return j;
}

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
                a.density_ptsm2, a.density_std_ptsm2, toString(a.density_class).c_str(), a.bbox_density_ptsm2, a.samples,
                a.spacing.median_m, a.spacing.p90_m, a.spacing.p99_m, a.step_size_m, a.safe_distance_m,
                a.cspace.min_m.x() + o.x(), a.cspace.max_m.x() + o.x(), a.cspace.min_m.y() + o.y(),
                a.cspace.max_m.y() + o.y(), a.cspace.min_m.z() + o.z(), a.cspace.max_m.z() + o.z(), a.ground_z_m + o.z(),
                a.top_z_m + o.z());
  return buf;
}

}  // namespace torrt::cli
