// The bindings of fly() and flight_check().
#include "bindings.hpp"

namespace torrt_py {

void bindFlight(py::module_& m) {
  // ---- fly
  torrtClass<PyFlight>(m, "Flight", "A simulated flight from torrt.fly(). File frame, SI units.")
      .def_property_readonly(
          "ok", [](const PyFlight& s) { return s.status == "completed"; },
          "completed, and (with map / battery_wh) none of the failures below")
      .def_property_readonly(
          "status", [](const PyFlight& s) { return s.status; },
          "torrt_fly's status: 'completed', 'diverged', 'integrator_failed'; with map "
          "'outside_known_map', 'collided', 'margin_violated'; with battery_wh 'battery_exhausted'")
      .def_property_readonly("message", [](const PyFlight& s) { return s.message; })
      .def_property_readonly(
          "simulation_status", [](const PyFlight& s) { return toString(s.result.status); },
          "the simulator's own status: 'completed', 'diverged' or 'integrator_failed'")
      .def_property_readonly(
          "clearance",
          [](const PyFlight& s) -> py::object {
            if (!s.clearance) return py::none();
            const FlightClearance& c = *s.clearance;
            py::dict d;
            d["safe_distance_m"] = c.safe_distance_m;
            d["body_radius_m"] = c.body_radius_m;
            d["min_clearance_m"] = c.min_clearance_m;
            d["min_clearance_t_s"] = c.min_clearance_t_s;
            d["min_clearance_at_m"] = vecArray(c.min_clearance_at);
            d["planned_min_clearance_m"] = c.planned_min_clearance_m;
            d["margin_violated"] = c.min_clearance_m < c.safe_distance_m;
            d["collided"] = c.min_clearance_m < c.body_radius_m;
            d["samples_outside_map"] = c.samples_outside_map;
            d["samples_above_ceiling"] = c.samples_above_ceiling;
            return d;
          },
          "with map: torrt_fly's clearance report, the exact distance of the flown polyline from the map [m], "
          "when [s] and where [m] it is closest (None without map)")
      .def_property_readonly(
          "times",
          [](const PyFlight& s) {
            const auto& log = s.result.log;
            py::array_t<double> out(static_cast<py::ssize_t>(log.size()));
            auto w = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < log.size(); ++i) w(static_cast<py::ssize_t>(i)) = log[i].t_s;
            return out;
          },
          "(T,) log times [s]")
      .def_property_readonly(
          "positions",
          [](const PyFlight& s) {
            return logArray(s, 3, [&](const FlightSample& f, double* row) {
              for (int c = 0; c < 3; ++c) row[c] = f.state.p_w_m[c] + s.offset[c];
            });
          },
          "(T, 3) flown positions [m]")
      .def_property_readonly(
          "desired_positions",
          [](const PyFlight& s) {
            return logArray(s, 3, [&](const FlightSample& f, double* row) {
              for (int c = 0; c < 3; ++c) row[c] = f.desired.p_w_m[c] + s.offset[c];
            });
          },
          "(T, 3) the trajectory's positions at the log times [m]")
      .def_property_readonly(
          "velocities",
          [](const PyFlight& s) {
            return logArray(s, 3, [&](const FlightSample& f, double* row) {
              for (int c = 0; c < 3; ++c) row[c] = f.state.v_w_mps[c];
            });
          },
          "(T, 3) flown velocities [m/s]")
      .def_property_readonly(
          "rotor_thrusts",
          [](const PyFlight& s) {
            return logArray(s, 4, [&](const FlightSample& f, double* row) {
              for (int c = 0; c < 4; ++c) row[c] = f.rotor_thrust_N[c];
            });
          },
          "(T, 4) rotor thrusts [N]")
      .def_property_readonly(
          "rms_error_m", [](const PyFlight& s) { return s.result.metrics.rms_position_error_m; },
          "RMS of |p - p_des| over every controller tick [m]")
      .def_property_readonly("max_error_m", [](const PyFlight& s) { return s.result.metrics.max_position_error_m; })
      .def_property_readonly("final_error_m", [](const PyFlight& s) { return s.result.metrics.final_position_error_m; })
      .def_property_readonly("max_tilt_rad", [](const PyFlight& s) { return s.result.metrics.max_tilt_rad; })
      .def_property_readonly("max_thrust_N", [](const PyFlight& s) { return s.result.metrics.max_thrust_N; })
      .def_property_readonly("max_speed_mps", [](const PyFlight& s) { return s.result.metrics.max_speed_mps; })
      .def_property_readonly("time_reached_s", [](const PyFlight& s) { return s.result.time_reached_s; })
      .def_property_readonly("flight_time_s",
                             [](const PyFlight& s) { return s.result.time_reached_s - s.start_time_s; })
      .def_property_readonly(
          "energy_wh", [](const PyFlight& s) { return s.energy.energy_Wh; },
          "rotor energy (momentum theory, torrt_fly's model) [Wh]")
      .def_property_readonly("integrator_steps", [](const PyFlight& s) { return s.result.integrator_steps; })
      .def("__repr__", [](const PyFlight& s) {
        return "<torrt.Flight " + toString(s.result.status) + ": rms error " +
               formatNumber(s.result.metrics.rms_position_error_m) + " m>";
      });

  m.def("fly", &flyPy, py::arg("trajectory"), py::kw_only(), py::arg("wind") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 1.0, py::arg("seed") = 1,
        py::arg("rate") = 500.0, py::arg("log_rate") = 100.0, py::arg("settle_time") = 2.0,
        py::arg("integrator") = "adams", py::arg("rtol") = 1e-6, py::arg("atol") = 1e-6,
        py::arg("restart_each_tick") = false, py::arg("motor_time_constant") = 0.0, py::arg("mass_ratio") = 1.0,
        py::arg("inertia_ratio") = 1.0, py::arg("position_noise") = 0.0, py::arg("velocity_noise") = 0.0,
        py::arg("attitude_noise") = 0.0, py::arg("rate_noise") = 0.0, py::arg("paper_controller") = false,
        py::arg("map") = nullptr, py::arg("safe_distance") = py::none(), py::arg("body_radius") = py::none(),
        py::arg("battery_wh") = py::none(),
        "Flies a trajectory with torrt_fly's simulated quadrotor (13-state model, CVODE, cascaded\n"
        "controller). trajectory: a Trajectory (flown exactly) or a (T, 10..12) array in the\n"
        "trajectory.csv columns (interpolated as torrt_fly does). Keywords are torrt_fly's flags:\n"
        "wind (vx, vy, vz) [m/s], gust_intensity [m/s], gust_time_constant [s], seed, rate (controller)\n"
        "[Hz], log_rate [Hz], settle_time [s], integrator 'adams'|'bdf', rtol, atol, motor_time_constant\n"
        "[s], mass_ratio, inertia_ratio, position_noise [m], velocity_noise [m/s], attitude_noise [rad],\n"
        "rate_noise [rad/s], paper_controller, and for the clearance report map (a Map; its kind is the rule),\n"
        "safe_distance [m] (None: from the map analysis, seeded by seed), body_radius [m] (None: arm +\n"
        "rotor radius, 0.352 m) and battery_wh [Wh]. Failures are statuses, as torrt_fly's exit codes:\n"
        "diverged, outside_known_map, collided, margin_violated, battery_exhausted. The GIL is released\n"
        "while flying.");

  // ---- flight check
  torrtClass<PyFlightCheck>(m, "FlightCheck", "What torrt.flight_check() found. File frame, SI units.")
      .def_property_readonly("passed", [](const PyFlightCheck& s) { return s.result.passed(); })
      .def_property_readonly(
          "status", [](const PyFlightCheck& s) { return toString(s.result.status); },
          "'passed', 'margin_limit', 'replan_failed' or 'flight_failed'")
      .def_property_readonly("message", [](const PyFlightCheck& s) { return s.result.message; })
      .def_property_readonly(
          "margin_m", [](const PyFlightCheck& s) { return s.result.margin_m; },
          "the clearance margin beyond S the returned trajectory was certified with [m]")
      .def_property_readonly(
          "worst_clearance_m", [](const PyFlightCheck& s) { return s.result.worst_clearance_m; },
          "the smallest exact clearance of the returned trajectory's flights [m]")
      .def_property_readonly(
          "plan", [](const PyFlightCheck& s) { return s.plan; }, "the returned path (the given plan unless re-planned)")
      .def_property_readonly(
          "trajectory", [](const PyFlightCheck& s) { return s.trajectory; },
          "the returned trajectory (torrt_plan --wind-envelope's path.csv and trajectory.csv)")
      .def_property_readonly(
          "rounds",
          [](const PyFlightCheck& s) {
            const Vec3 off = s.trajectory.context->map.map->offset();
            py::list rounds;
            for (const FlightCheckRound& r : s.result.rounds) {
              py::list flights;
              for (const CheckFlight& f : r.flights) {
                py::dict d;
                d["wind_mps"] = vecArray(f.wind_w_mps);
                d["gust_seed"] = f.seed;
                d["status"] = toString(f.status);
                d["min_clearance_m"] = f.min_clearance_m;
                d["min_clearance_t_s"] = f.min_clearance_t_s;
                d["min_clearance_at_m"] = vecArray(f.min_clearance_at + off);
                d["rms_error_m"] = f.rms_error_m;
                d["max_error_m"] = f.max_error_m;
                d["samples_outside_map"] = f.samples_outside_map;
                flights.append(d);
              }
              py::dict d;
              d["margin_m"] = r.margin_m;
              d["worst_clearance_m"] = r.worst_clearance_m;
              d["worst_error_m"] = r.worst_error_m;
              d["flights"] = flights;
              rounds.append(d);
            }
            return rounds;
          },
          "every round: its margin [m], worst clearance [m], worst tracking error [m] and flights")
      .def("__repr__", [](const PyFlightCheck& s) {
        return "<torrt.FlightCheck " + toString(s.result.status) + ": margin " + formatNumber(s.result.margin_m) +
               " m, worst clearance " + formatNumber(s.result.worst_clearance_m) + " m>";
      });

  m.def("flight_check", &flightCheckPy, py::arg("trajectory"), py::kw_only(), py::arg("wind_envelope"),
        py::arg("gust_intensity") = py::none(), py::arg("envelope_directions") = 8, py::arg("envelope_seeds") = 1,
        py::arg("seed") = py::none(),
        "torrt_plan --wind-envelope: flies a trajectory smoothed from a PlanResult in simulation with\n"
        "wind_envelope [m/s] of mean wind from envelope_directions horizontal directions, with gusts\n"
        "(gust_intensity [m/s] per axis, default 0.3 x wind_envelope; envelope_seeds gust seeds per\n"
        "direction, from seed, default the plan's), measures each flight's exact clearance, and where\n"
        "one misses S re-plans and re-smooths with a margin (docs/flight.md). A check that does not pass\n"
        "is a status (torrt_plan's exit code 11), not an error. The GIL is released while it runs.");
}

}  // namespace torrt_py
