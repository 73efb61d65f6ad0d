// The JSON form of every reported struct (report_json.hpp).
#include "torrt/io/report_json.hpp"

#include "torrt/core/types.hpp"

namespace torrt {
namespace {
Json optional(const std::optional<double>& v) { return v ? Json(*v) : Json(); }
}  // namespace

Json vecJson(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json aabbJson(const Aabb& box, const Vec3& offset) {
  return Json::object().set("min_m", vecJson(box.min_m + offset)).set("max_m", vecJson(box.max_m + offset));
}

Json toJson(const PointCloudMap& map, MapKind kind, const std::string& format) {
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

Json toJson(const RawCloud& f) {
  Json j = Json::object();
  j.set("format", f.format);
  j.set("crs", f.crs.empty() ? Json() : Json(f.crs));
  j.set("unit_to_m", f.unit_to_m);
  j.set("vertical_unit_to_m", f.vertical_unit_to_m);
  if (!f.units_note.empty()) j.set("units_note", f.units_note);
  if (!f.classes_note.empty()) {
    j.set("class_dropped", f.class_dropped);
    j.set("classes_requested", f.classes_requested);
    j.set("classes_note", f.classes_note);
  }
  if (f.files.size() > 1) {
    Json files = Json::array();
    for (const auto& p : f.files) files.push(p);
    j.set("files", files);
  }
  if (f.crop_dropped) j.set("crop_dropped", f.crop_dropped);
  if (f.float32_coordinates) j.set("float32_coordinate_step_m", f.coordinate_step_m);
  return j;
}

void setMapFrame(Json& map_json, const RawCloud* f) {
  map_json.set("crs", f && !f->crs.empty() ? Json(f->crs) : Json());
  map_json.set("unit_to_m", f ? f->unit_to_m : 1.0);
  map_json.set("vertical_unit_to_m", f ? f->vertical_unit_to_m : 1.0);
  if (f && !f->classes_note.empty())
    map_json.set("clearance_against", f->classes_requested
                                          ? "the points of the classes kept as requested (map.file.classes_note)"
                                          : "the points of every class but noise 7 and 18 (map.file.classes_note)");
  if (f) map_json.set("file", toJson(*f));
}

Json toJson(const CleaningOptions& o) {
  return Json::object()
      .set("drop_duplicates", o.drop_duplicates)
      .set("remove_outliers", o.remove_outliers)
      .set("outlier_neighbours", o.outlier_neighbours)
      .set("outlier_std_ratio", o.outlier_std_ratio)
      .set("voxel_size_m", o.voxel_size_m);
}

Json toJson(const AnalysisOptions& o) {
  return Json::object()
      .set("map_kind", toString(o.map_kind))
      .set("step_size_m", optional(o.step_size_m))
      .set("safe_distance_m", optional(o.safe_distance_m))
      .set("safe_ratio", o.safe_ratio)
      .set("ceiling_m", optional(o.ceiling_m))
      .set("bounds_m", o.bounds_m ? aabbJson(*o.bounds_m, Vec3::Zero()) : Json())
      .set("bounds_known_space", o.bounds_known_space)
      .set("min_density_ptsm2", o.min_density_ptsm2)
      .set("sample_fraction", o.sample_fraction)
      .set("min_samples", o.min_samples)
      .set("k_neighbours", o.k_neighbours)
      .set("density_radius_m", o.density_radius_m)
      .set("coordinate_step_m", o.coordinate_step_m)
      .set("seed", o.seed);
}

Json toJson(const MapAnalysis& a, const Vec3& offset) {
  Json j = Json::object();
  j.set("ok", a.ok);
  if (!a.ok) j.set("failure", a.failure);
  if (!a.warnings.empty()) {
    Json w = Json::array();
    for (const auto& s : a.warnings) w.push(s);
    j.set("warnings", w);
  }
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

Json toJson(const RrtOptions& o, MapKind kind) {
  return Json::object()
      .set("step_size_m", o.step_size_m)
      .set("goal_bias", o.goal_bias)
      .set("direct_connect", o.direct_connect)
      .set("greedy_steps", o.greedy_steps)
      .set("random_steps", o.randomSteps(kind))
      .set("free_space_tries", o.free_space_tries)
      .set("bidirectional", o.bidirectional)
      .set("goal_tree_after", o.goal_tree_after)
      .set("max_iterations", o.max_iterations)
      .set("max_time_s", o.max_time_s)
      .set("seed", o.seed);
}

Json toJson(const PlanResult& r) {
  Json j = Json::object();
  j.set("status", toString(r.status));
  if (!r.message.empty()) j.set("message", r.message);
  j.set("iterations", r.iterations);
  j.set("tree_size", r.tree_size);
  j.set("goal_tree_from_iteration", r.goal_tree_from_iteration);
  j.set("collision_queries", r.collision_queries);
  j.set("waypoints", r.path.size());
  j.set("path_length_m", r.length_m);
  j.set("seed", r.seed);
  return j;
}

Json toJson(const KinematicLimits& l) {
  Json j = Json::object();
  j.set("max_speed_mps", l.max_speed_mps);
  j.set("max_accel_mps2", l.max_accel_mps2);
  j.set("max_vertical_speed_mps", l.max_vertical_speed_mps ? Json(*l.max_vertical_speed_mps) : Json());
  j.set("max_vertical_accel_mps2", l.max_vertical_accel_mps2 ? Json(*l.max_vertical_accel_mps2) : Json());
  return j;
}

Json toJson(const ShortcutOptions& o) {
  Json j = Json::object();
  j.set("densify_spacing_m", o.densify_spacing_m);
  j.set("margin_m", o.margin_m);
  j.set("random_iterations", o.random_iterations);
  j.set("passes", o.passes);
  j.set("seed", o.seed);
  return j;
}

Json toJson(const SmoothingOptions& o) {
  Json j = Json::object();
  j.set("smoother", toString(o.kind));
  j.set("limits", toJson(o.limits));
  j.set("shortcut", toJson(o.shortcut));
  Json ms = Json::object();
  ms.set("optimise_times", o.minsnap.optimise_times);
  ms.set("max_time_iterations", o.minsnap.max_time_iterations);
  ms.set("max_segment_m", o.minsnap.max_segment_m);
  ms.set("corner_cut_m", o.minsnap.corner_cut_m);
  j.set("minsnap", ms);
  Json bs = Json::object();
  bs.set("spacing_m", o.bspline.spacing_m);
  j.set("bspline", bs);
  Json rep = Json::object();
  rep.set("max_repairs", o.repair.max_repairs);
  j.set("repair", rep);
  j.set("retime_iterations", o.retime_iterations);
  j.set("sample_rate_hz", o.sample_rate_hz);
  j.set("yaw_mode", toString(o.yaw_mode));
  j.set("fixed_yaw_rad", o.fixed_yaw_rad);
  j.set("max_duration_s", o.max_duration_s);
  return j;
}

Json toJson(const SmoothingResult& r) {
  Json j = Json::object();
  j.set("status", toString(r.status));
  j.set("message", r.message);
  j.set("smoother", toString(r.kind));
  j.set("certified", r.certified);
  j.set("fallback_used", r.fallback_used);
  j.set("waypoints", r.waypoints.size());
  j.set("length_before_m", r.length_before_m);
  j.set("length_after_m", r.length_after_m);
  j.set("duration_s", r.duration_s);
  j.set("trajectory_length_m", r.trajectory_length_m);
  j.set("max_speed_mps", r.max_speed_mps);
  j.set("max_accel_mps2", r.max_accel_mps2);
  j.set("max_vertical_speed_mps", r.max_vertical_speed_mps);
  j.set("max_vertical_accel_mps2", r.max_vertical_accel_mps2);
  // The certificate's own number: a lower bound (its queries answer 0 once a point is surely
  // closer than S), not the clearance; reports state the truth separately.
  j.set("certificate_min_clearance_m", r.min_clearance_m);
  Json solver = Json::object();
  solver.set("iterations", r.solver_iterations);
  solver.set("converged", r.solver_converged);
  solver.set("repairs", r.repairs);
  j.set("solver", solver);
  Json sc = Json::object();
  sc.set("greedy", r.greedy_shortcuts);
  sc.set("random", r.random_shortcuts);
  j.set("shortcuts", sc);
  j.set("clearance_queries", r.clearance_queries);
  j.set("smoothing_time_s", r.smoothing_time_s);
  j.set("seed", r.seed);
  return j;
}

Json toJson(const FlightMetrics& m) {
  Json j = Json::object();
  j.set("rms_position_error_m", m.rms_position_error_m);
  j.set("max_position_error_m", m.max_position_error_m);
  j.set("final_position_error_m", m.final_position_error_m);
  j.set("max_tilt_rad", m.max_tilt_rad);
  j.set("max_tilt_deg", m.max_tilt_rad * 180.0 / kPi);
  j.set("max_thrust_N", m.max_thrust_N);
  j.set("max_rotor_thrust_N", m.max_rotor_thrust_N);
  j.set("max_speed_mps", m.max_speed_mps);
  j.set("saturated_ticks", m.saturated_ticks);
  j.set("controller_ticks", m.ticks);
  return j;
}

Json toJson(const SimOptions& sim) {
  return Json::object()
      .set("controller_rate_hz", sim.controller_rate_hz)
      .set("log_every_n_ticks", sim.log_every_n_ticks)
      .set("settle_time_s", sim.settle_time_s)
      .set("max_position_error_m", sim.max_position_error_m)
      .set("max_tilt_rad", sim.max_tilt_rad)
      .set("integrator", Json::object()
                             .set("method", toString(sim.integrator.method))
                             .set("rel_tol", sim.integrator.rel_tol)
                             .set("abs_tol", sim.integrator.abs_tol)
                             .set("max_steps", sim.integrator.max_steps)
                             .set("restart_each_tick", sim.restart_each_tick));
}

Json toJson(const QuadrotorParams& plant) {
  return Json::object()
      .set("mass_kg", plant.mass_kg)
      .set("inertia_kgm2", vecJson(plant.inertia_kgm2))
      .set("arm_length_m", plant.arm_length_m)
      .set("thrust_coeff_N_per_radps2", plant.thrust_coeff_N_per_radps2)
      .set("drag_coeff_Nm_per_radps2", plant.drag_coeff_Nm_per_radps2)
      .set("rotor_speed_min_radps", plant.rotor_speed_min_radps)
      .set("rotor_speed_max_radps", plant.rotor_speed_max_radps)
      .set("rotor_thrust_max_N", plant.rotorThrustMaxN())
      .set("gravity_mps2", plant.gravity_mps2)
      .set("linear_drag_Ns_per_m", vecJson(plant.linear_drag_Ns_per_m))
      .set("motor_time_constant_s", plant.motor_time_constant_s);
}

Json toJson(const ControllerOptions& ctl) {
  return Json::object()
      .set("paper_exact", ctl.paper_exact)
      .set("kp_pos_per_s2", vecJson(ctl.gains.kp_pos_per_s2))
      .set("kv_pos_per_s", vecJson(ctl.gains.kv_pos_per_s))
      .set("kp_att_per_s2", vecJson(ctl.gains.kp_att_per_s2))
      .set("kv_att_per_s", vecJson(ctl.gains.kv_att_per_s))
      .set("max_tilt_rad", ctl.max_tilt_rad)
      .set("max_acceleration_mps2", ctl.max_acceleration_mps2)
      .set("observer_bandwidth_radps", ctl.paper_exact ? 0.0 : ctl.observer_bandwidth_radps)
      .set("max_disturbance_mps2", ctl.max_disturbance_mps2);
}

Json toJson(const DisturbanceOptions& d) {
  return Json::object()
      .set("wind_w_mps", vecJson(d.wind_w_mps))
      .set("gust_intensity_mps", d.gust_intensity_mps)
      .set("gust_time_constant_s", d.gust_time_constant_s)
      .set("controller_mass_ratio", d.controller_mass_ratio)
      .set("controller_inertia_ratio", d.controller_inertia_ratio)
      .set("position_noise_m", d.position_noise_m)
      .set("velocity_noise_mps", d.velocity_noise_mps)
      .set("attitude_noise_rad", d.attitude_noise_rad)
      .set("rate_noise_radps", d.rate_noise_radps)
      .set("seed", d.seed);
}

Json toJson(const PowerModel& m) {
  return Json::object()
      .set("rotor_radius_m", m.rotor_radius_m)
      .set("figure_of_merit", m.figure_of_merit)
      .set("drive_efficiency", m.drive_efficiency)
      .set("air_density_kgpm3", m.air_density_kgpm3)
      .set("avionics_W", m.avionics_W);
}

Json toJson(const EnergyUse& e) {
  return Json::object()
      .set("energy_Wh", e.energy_Wh)
      .set("mean_power_W", e.mean_power_W)
      .set("peak_power_W", e.peak_power_W)
      .set("duration_s", e.duration_s);
}

Json toJson(const WindEnvelope& e) {
  return Json::object()
      .set("wind_mps", e.wind_mps)
      .set("gust_intensity_mps", e.gust_intensity_mps)
      .set("gust_time_constant_s", e.gust_time_constant_s)
      .set("directions", e.directions)
      .set("first_direction_rad", e.first_direction_rad)
      .set("seeds_per_direction", e.seeds_per_direction)
      .set("seed", e.seed);
}

Json toJson(const FlightCheckResult& r, const Vec3& offset) {
  Json rounds = Json::array();
  for (const FlightCheckRound& round : r.rounds) {
    Json flights = Json::array();
    for (const CheckFlight& f : round.flights)
      flights.push(Json::object()
                       .set("wind_mps", vecJson(f.wind_w_mps))
                       .set("gust_seed", f.seed)
                       .set("status", toString(f.status))
                       .set("min_clearance_m", f.min_clearance_m)
                       .set("min_clearance_t_s", f.min_clearance_t_s)
                       .set("min_clearance_at_m", vecJson(f.min_clearance_at + offset))
                       .set("rms_error_m", f.rms_error_m)
                       .set("max_error_m", f.max_error_m)
                       .set("samples_outside_map", f.samples_outside_map));
    rounds.push(Json::object()
                    .set("margin_m", round.margin_m)
                    .set("worst_clearance_m", round.worst_clearance_m)
                    .set("worst_error_m", round.worst_error_m)
                    .set("flights", flights));
  }
  return Json::object()
      .set("status", toString(r.status))
      .set("message", r.message)
      .set("margin_m", r.margin_m)
      .set("worst_flown_clearance_m", r.worst_clearance_m)
      .set("rounds", rounds);
}

}  // namespace torrt
