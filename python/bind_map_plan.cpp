// The bindings of the map, its analysis, plan() and smooth().
#include "bindings.hpp"

namespace torrt_py {

/// sample()'s and trajectory_csv()'s rate_hz, checked: in (0, 10000] and giving at least the start
/// and the end rows (pipeline.cpp).
double sampleRate(const PyTrajectory& t, std::optional<double> rate_hz);

namespace {
/// A trajectory's measured value, or None for an empty trajectory (nothing was measured).
py::object ifNotEmpty(const PyTrajectory& s, double value) {
  if (s.result.trajectory.empty()) return py::none();
  return py::float_(value);
}
}  // namespace

void bindMapAndPlan(py::module_& m) {
  // ---- Map
  torrtClass<PyMap>(m, "Map",
                    "A cleaned point-cloud map with its kd-tree. Immutable: every method is safe to call from "
                    "several threads at once. Coordinates are the file's frame, metres.")
      .def_static("from_points", &fromPointsPy, py::arg("points"), py::arg("kind") = "airborne",
                  py::arg("name") = "array", py::arg("remove_outliers") = false, py::arg("voxel_size") = 0.0,
                  py::arg("keep_duplicates") = false,
                  "Map from an (N, 3) array-like of x, y, z [m] (float64 C-contiguous arrays are read in place).\n"
                  "kind: 'airborne' (2.5D: below a sampled point is solid) or 'full3d'. Non-finite points and\n"
                  "exact duplicates are dropped (keep_duplicates=True keeps them); remove_outliers and\n"
                  "voxel_size [m] clean as torrt_plan's --remove-outliers / --voxel-size. Raises MapError if no\n"
                  "usable point remains. The GIL is released while the kd-tree is built.")
      .def_property_readonly(
          "kind", [](const PyMap& s) { return toString(s.kind); },
          "'airborne' or 'full3d': the obstacle model plans use")
      .def_property_readonly(
          "source", [](const PyMap& s) { return s.map->source(); }, "file path or name")
      .def_property_readonly(
          "format", [](const PyMap& s) { return s.format; },
          "file format ('ply-binary_little_endian', 'las-1.2-pdrf3', ...), 'array' or 'generated'")
      .def_property_readonly(
          "crs", [](const PyMap& s) { return s.info.crs; }, "the file's CRS ('' if none stated)")
      .def("__len__", [](const PyMap& s) { return s.map->size(); })
      .def_property_readonly(
          "size", [](const PyMap& s) { return s.map->size(); }, "number of points after cleaning")
      .def_property_readonly(
          "points",
          [](const PyMap& s) {
            const auto& pts = s.map->points();
            const Vec3 off = s.map->offset();
            py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(3)});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < pts.size(); ++i)
              for (int c = 0; c < 3; ++c) w(static_cast<py::ssize_t>(i), c) = static_cast<double>(pts[i][c]) + off[c];
            return out;
          },
          "(N, 3) float64 copy of the cleaned points, file frame [m] (stored as float32 in the local frame)")
      .def_property_readonly(
          "bounds", [](const PyMap& s) { return boxArray(s.map->bounds(), s.map->offset()); },
          "(2, 3): minimum and maximum corner of the points, file frame [m]")
      .def_property_readonly(
          "offset", [](const PyMap& s) { return vecArray(s.map->offset()); },
          "file frame minus the internal local frame [m] (non-zero for UTM-sized coordinates)")
      .def_property_readonly(
          "cleaning", [](const PyMap& s) { return cleaningDict(s.map->cleaning()); },
          "what cleaning did, in point counts")
      .def(
          "nearest_distance",
          [](const PyMap& s, const py::object& p) {
            const Vec3 q = s.map->toLocal(toVec3(p, "p"));
            py::gil_scoped_release release;
            return s.map->nearestDistance(q);
          },
          py::arg("p"), "Distance [m] from p (file frame) to the nearest map point (exact, kd-tree).")
      .def(
          "analyze",
          [](const PyMap& s, const py::object& seed, std::optional<double> step_size,
             std::optional<double> safe_distance, double safe_ratio, std::optional<double> ceiling,
             double min_density) {
            return runAnalysis(
                s, analysisKeywords(u64Arg(seed, "seed"), step_size, safe_distance, safe_ratio, ceiling, min_density));
          },
          py::arg("seed") = 1, py::arg("step_size") = py::none(), py::arg("safe_distance") = py::none(),
          py::arg("safe_ratio") = 0.6, py::arg("ceiling") = py::none(), py::arg("min_density") = 0.25,
          "The map analysis (Algorithm 3) torrt_plan --analyze-only prints: density, spacing, StepSize,\n"
          "safe distance S and C-space. The keywords are torrt_plan's: seed (subsample), step_size [m],\n"
          "safe_distance [m], safe_ratio (S = ratio x StepSize, in [0.5, 0.8]), ceiling (absolute\n"
          "altitude [m]) and min_density [pts/m^2]. Never raises for a sparse map: see Analysis.ok.")
      .def("__repr__", [](const PyMap& s) {
        return "<torrt.Map " + s.map->source() + ": " + std::to_string(s.map->size()) + " points, " + toString(s.kind) +
               ">";
      });

  m.def("load_map", &loadMapPy, py::arg("path"), py::arg("kind") = "airborne", py::arg("remove_outliers") = false,
        py::arg("voxel_size") = 0.0, py::arg("keep_duplicates") = false,
        "Reads and cleans a map file, as torrt_plan --map does: .ply, .pcd, .xyz/.txt/.csv, .las, .3dmap.\n"
        "kind: 'airborne' (default) or 'full3d'. Raises IoError (missing, unreadable or malformed file)\n"
        "or MapError (no usable points), with torrt_plan's message. The GIL is released while loading.");
  m.def("campus", &campusPy, py::arg("kind") = "airborne",
        "The embedded campus map torrt_plan uses without --map (270 x 270 x 53 m, 352,663 points).");
  m.def(
      "campus_presets",
      []() {
        py::list out;
        for (const auto& q : campusPresets()) out.append(py::make_tuple(q.id, vecArray(q.start), vecArray(q.goal)));
        return out;
      },
      "The paper's test cases on the campus map (torrt_plan --preset N): a list of (id, start, goal) [m].");

  // ---- Analysis
  torrtClass<PyAnalysis>(m, "Analysis", "The map analysis (Algorithm 3). Lengths in metres, file frame.")
      .def_property_readonly(
          "ok", [](const PyAnalysis& s) { return s.a.ok; }, "False: the map cannot be planned on")
      .def_property_readonly(
          "failure", [](const PyAnalysis& s) { return s.a.failure; }, "why not, when not ok")
      .def_property_readonly("points", [](const PyAnalysis& s) { return s.a.points; })
      .def_property_readonly(
          "samples", [](const PyAnalysis& s) { return s.a.samples; }, "subsample size")
      .def_property_readonly(
          "density", [](const PyAnalysis& s) { return s.a.density_ptsm2; }, "mean surface density [pts/m^2]")
      .def_property_readonly(
          "density_std", [](const PyAnalysis& s) { return s.a.density_std_ptsm2; }, "[pts/m^2]")
      .def_property_readonly(
          "bbox_density", [](const PyAnalysis& s) { return s.a.bbox_density_ptsm2; },
          "points / footprint area [pts/m^2]")
      .def_property_readonly("density_class", [](const PyAnalysis& s) { return toString(s.a.density_class); })
      .def_property_readonly(
          "spacing",
          [](const PyAnalysis& s) {
            py::dict d;
            d["min_m"] = s.a.spacing.min_m;
            d["median_m"] = s.a.spacing.median_m;
            d["mean_m"] = s.a.spacing.mean_m;
            d["p90_m"] = s.a.spacing.p90_m;
            d["p99_m"] = s.a.spacing.p99_m;
            d["max_m"] = s.a.spacing.max_m;
            return d;
          },
          "nearest-neighbour spacing statistics of the subsample [m]")
      .def_property_readonly(
          "step_size_m", [](const PyAnalysis& s) { return s.a.step_size_m; }, "RRT StepSize [m]")
      .def_property_readonly(
          "safe_distance_m", [](const PyAnalysis& s) { return s.a.safe_distance_m; }, "safe distance S [m]")
      .def_property_readonly("ground_z_m", [](const PyAnalysis& s) { return s.a.ground_z_m + s.offset.z(); })
      .def_property_readonly("top_z_m", [](const PyAnalysis& s) { return s.a.top_z_m + s.offset.z(); })
      .def_property_readonly(
          "cspace", [](const PyAnalysis& s) { return boxArray(s.a.cspace, s.offset); },
          "(2, 3): the C-space box, minimum and maximum corner [m]")
      .def_property_readonly("map_kind", [](const PyAnalysis& s) { return toString(s.a.map_kind); })
      .def_property_readonly("seed", [](const PyAnalysis& s) { return s.a.seed; })
      .def_property_readonly(
          "analysis_time_s", [](const PyAnalysis& s) { return s.a.analysis_time_s; }, "wall time [s]")
      .def("__repr__", [](const PyAnalysis& s) {
        return "<torrt.Analysis " + std::string(s.a.ok ? "ok" : "FAIL") + ": density " +
               formatNumber(s.a.density_ptsm2) + " pts/m^2, StepSize " + formatNumber(s.a.step_size_m) + " m, S " +
               formatNumber(s.a.safe_distance_m) + " m>";
      });

  // ---- plan
  torrtClass<PyPlan>(m, "PlanResult", "What torrt.plan() found. Lengths in metres, file frame.")
      .def_property_readonly("solved", [](const PyPlan& s) { return s.result.solved(); })
      .def_property_readonly(
          "status", [](const PyPlan& s) { return toString(s.result.status); }, "'solved', 'timeout', 'iteration_limit'")
      .def_property_readonly(
          "message", [](const PyPlan& s) { return s.result.message; }, "why not solved ('' when solved)")
      .def_property_readonly(
          "path", [](const PyPlan& s) { return pathArray(s.result.path, s.context->map.map->offset()); },
          "(K, 3) float64: the certified RRT path, start first, goal last ((0, 3) unless solved)")
      .def_property_readonly("start", [](const PyPlan& s) { return vecArray(s.start_file); })
      .def_property_readonly("goal", [](const PyPlan& s) { return vecArray(s.goal_file); })
      .def_property_readonly("length_m", [](const PyPlan& s) { return s.result.length_m; })
      .def_property_readonly(
          "min_clearance_m",
          [](const PyPlan& s) -> py::object {
            if (!s.has_truth) return py::none();
            return py::float_(s.truth.clearance_m);
          },
          "exact distance of the path from the map under its rule [m] (None unless solved)")
      .def_property_readonly(
          "min_clearance_at",
          [](const PyPlan& s) -> py::object {
            if (!s.has_truth) return py::none();
            return vecArray(s.context->map.map->toFile(s.truth.at));
          },
          "the point of the path where it is closest to the map [m]")
      .def_property_readonly("seed", [](const PyPlan& s) { return s.result.seed; })
      .def_property_readonly("iterations", [](const PyPlan& s) { return s.result.iterations; })
      .def_property_readonly("tree_size", [](const PyPlan& s) { return s.result.tree_size; })
      .def_property_readonly("collision_queries", [](const PyPlan& s) { return s.result.collision_queries; })
      .def_property_readonly(
          "planning_time_s", [](const PyPlan& s) { return s.result.planning_time_s; }, "wall time of the search [s]")
      .def_property_readonly("step_size_m", [](const PyPlan& s) { return s.context->analysis.a.step_size_m; })
      .def_property_readonly(
          "safe_distance_m", [](const PyPlan& s) { return s.context->checker->safeDistance(); },
          "S [m]: every point of the path is at least this far from the map")
      .def_property_readonly(
          "analysis", [](const PyPlan& s) { return s.context->analysis; }, "the map analysis the plan ran with")
      .def("__repr__", [](const PyPlan& s) {
        return "<torrt.PlanResult " + toString(s.result.status) + ": " + std::to_string(s.result.path.size()) +
               " waypoints, " + formatNumber(s.result.length_m) + " m>";
      });

  m.def("plan", &planPy, py::arg("map"), py::arg("start"), py::arg("goal"), py::kw_only(), py::arg("goal_bias") = 0.1,
        py::arg("step_size") = py::none(), py::arg("safe_distance") = py::none(), py::arg("safe_ratio") = 0.6,
        py::arg("seed") = 1, py::arg("max_time") = 5.0, py::arg("max_iterations") = 1000000,
        py::arg("bidirectional") = false, py::arg("free_space_tries") = 10, py::arg("random_steps") = 0,
        py::arg("ceiling") = py::none(), py::arg("min_density") = 0.25,
        "Plans a certified collision-free path from start to goal (x, y, z in the map file's frame [m]),\n"
        "as torrt_plan does: map analysis, target-oriented RRT, every edge re-certified. Keywords are\n"
        "torrt_plan's flags with its defaults:\n"
        "  goal_bias        p_g, probability that the sample is the goal, in [0, 1]\n"
        "  step_size        RRT StepSize [m] (None: from the map analysis)\n"
        "  safe_distance    S [m] (None: safe_ratio x StepSize)\n"
        "  safe_ratio       S / StepSize in [0.5, 0.8] when safe_distance is None\n"
        "  seed             planner and analysis seed\n"
        "  max_time         planning budget [s], a finite number > 0; max_iterations: iteration budget, >= 1\n"
        "  bidirectional    also grow a tree from the goal\n"
        "  free_space_tries redraws of surely-blocked samples, [0, 1000]\n"
        "  random_steps     StepSizes toward a random sample per iteration (0 = auto)\n"
        "  ceiling          top of the C-space, absolute altitude [m] (None: over the tallest structure)\n"
        "  min_density      analysis failure threshold [pts/m^2]\n"
        "The map kind and cleaning come from the Map. No path within the budget is a status (solved is\n"
        "False), not an error. Raises InvalidArgument (bad option, start/goal not free, with why),\n"
        "MapUnusable (the analysis failed). The GIL is released while planning; several plans may run in\n"
        "threads on one Map. Ctrl-C (KeyboardInterrupt) stops a plan in the main thread.");

  // ---- smooth
  torrtClass<PyTrajectory>(m, "Trajectory",
                           "A certified, time-parameterised trajectory from torrt.smooth(). File frame, SI units.")
      .def_property_readonly("ok", [](const PyTrajectory& s) { return s.result.ok(); })
      .def_property_readonly(
          "status", [](const PyTrajectory& s) { return toString(s.result.status); },
          "'ok', 'repair_failed' (certified polyline fallback), 'limits_unreachable', "
          "'input_unsafe' (the last two: empty)")
      .def_property_readonly("message", [](const PyTrajectory& s) { return s.result.message; })
      .def_property_readonly("empty", [](const PyTrajectory& s) { return s.result.trajectory.empty(); })
      .def_property_readonly(
          "certified", [](const PyTrajectory& s) { return s.result.certified; },
          "clearance >= S certified along the whole continuous curve")
      .def_property_readonly("fallback_used", [](const PyTrajectory& s) { return s.result.fallback_used; })
      .def_property_readonly("smoother", [](const PyTrajectory& s) { return toString(s.options.kind); })
      .def_property_readonly(
          "waypoints",
          [](const PyTrajectory& s) { return pathArray(s.result.waypoints, s.context->map.map->offset()); },
          "(K, 3) float64: the (shortcut) waypoint path, the rows of torrt_plan's path.csv")
      .def_property_readonly("duration_s", [](const PyTrajectory& s) { return s.result.duration_s; })
      .def_property_readonly(
          "length_m", [](const PyTrajectory& s) { return s.result.trajectory_length_m; },
          "arc length of the trajectory [m]")
      .def_property_readonly("waypoints_length_m", [](const PyTrajectory& s) { return pathLength(s.result.waypoints); })
      .def_property_readonly("max_speed_mps", [](const PyTrajectory& s) { return s.result.max_speed_mps; })
      .def_property_readonly("max_accel_mps2", [](const PyTrajectory& s) { return s.result.max_accel_mps2; })
      .def_property_readonly(
          "min_clearance_m", [](const PyTrajectory& s) { return ifNotEmpty(s, s.truth.clearance_m); },
          "distance of the trajectory from the map [m]: exact for its 100 Hz chords less max|a| dt^2/8")
      .def_property_readonly(
          "min_clearance_t_s", [](const PyTrajectory& s) { return ifNotEmpty(s, s.truth.t_s); },
          "when the trajectory is closest to the map [s]")
      .def_property_readonly(
          "waypoints_min_clearance_m",
          [](const PyTrajectory& s) { return ifNotEmpty(s, s.waypoint_truth.clearance_m); },
          "exact distance of the waypoint polyline from the map [m]")
      .def_property_readonly("safe_distance_m",
                             [](const PyTrajectory& s) { return s.context->checker->safeDistance(); })
      .def_property_readonly("sample_rate_hz", [](const PyTrajectory& s) { return s.options.sample_rate_hz; })
      .def_property_readonly("seed", [](const PyTrajectory& s) { return s.result.seed; })
      .def_property_readonly(
          "columns", [](const PyTrajectory&) { return trajectoryCsvColumns(); },
          "the column names of sample(), those of trajectory.csv")
      .def("sample", &sampleArray, py::arg("rate_hz") = py::none(),
           "(T, 12) float64 array in the trajectory.csv columns (t_s, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps,\n"
           "ax_mps2, ay_mps2, az_mps2, yaw_rad, yaw_rate_radps): rows at t = k / rate_hz and one exactly at\n"
           "the end. rate_hz defaults to the sample_rate given to smooth() (100 Hz); formatted with '%.6f'\n"
           "the rows are torrt_plan's trajectory.csv. rate_hz must be in (0, 10000] and high enough to give\n"
           "the start and the end rows (1 / duration always is): a lower one raises InvalidArgument.")
      .def(
          "trajectory_csv",
          [](const PyTrajectory& s, std::optional<double> rate_hz) {
            const double rate = sampleRate(s, rate_hz);
            py::gil_scoped_release release;
            return trajectoryCsv(s.result.trajectory, rate, s.context->map.map->offset());
          },
          py::arg("rate_hz") = py::none(),
          "The text of torrt_plan's trajectory.csv for this trajectory (the library's writer): sample()'s rows,\n"
          "'%.6f', with the header. Write it with open(..., 'w').write(...).")
      .def(
          "path_csv",
          [](const PyTrajectory& s) {
            std::string out = "x_m,y_m,z_m\n";
            char buf[128];
            const Vec3 off = s.context->map.map->offset();
            for (const Vec3& p : s.result.waypoints) {
              const Vec3 q = p + off;
              std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f\n", q.x(), q.y(), q.z());
              out += buf;
            }
            return out;
          },
          "The text of torrt_plan's path.csv: the waypoints, '%.4f', with the header.")
      .def("__repr__", [](const PyTrajectory& s) {
        return "<torrt.Trajectory " + toString(s.options.kind) + " " + toString(s.result.status) + ": " +
               formatNumber(s.result.duration_s) + " s, " + std::to_string(s.result.waypoints.size()) + " waypoints>";
      });

  m.def("smooth", &smoothPy, py::arg("map"), py::arg("path"), py::kw_only(), py::arg("smoother") = "minsnap",
        py::arg("max_speed") = 5.0, py::arg("max_accel") = 3.0, py::arg("max_vertical_speed") = py::none(),
        py::arg("max_vertical_accel") = py::none(), py::arg("sample_rate") = 100.0, py::arg("yaw") = "velocity",
        py::arg("fixed_yaw") = 0.0, py::arg("seed") = py::none(), py::arg("step_size") = py::none(),
        py::arg("safe_distance") = py::none(), py::arg("safe_ratio") = 0.6, py::arg("ceiling") = py::none(),
        py::arg("min_density") = 0.25,
        "Smooths a path into a certified trajectory, as torrt_plan does after planning.\n"
        "path: a PlanResult (its analysis, S and C-space are reused; seed defaults to the plan's) or an\n"
        "(N, 3) array [m], which is checked under the analysis the keywords step_size, safe_distance,\n"
        "safe_ratio, ceiling, min_density and seed (default 1) give, as for plan().\n"
        "  smoother            'none', 'shortcut', 'bspline' or 'minsnap'\n"
        "  max_speed [m/s], max_accel [m/s^2], max_vertical_speed [m/s], max_vertical_accel [m/s^2]\n"
        "  sample_rate         default rate of Trajectory.sample() [Hz]\n"
        "  yaw                 'velocity' (face the direction of travel) or 'fixed' (fixed_yaw [rad])\n"
        "A trajectory that cannot meet the limits is a status (ok False, empty), not an error. Raises\n"
        "InvalidArgument for bad options. The GIL is released while smoothing.");
}

}  // namespace torrt_py
