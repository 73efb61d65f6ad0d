#pragma once
// The JSON form of every options and result struct that torrt writes into its reports
// (plan.json, analysis.json, flight.json, torrt_bench's results.json): one place, so that every
// output spells a struct the same way and no app hand-builds an echo of its parameters. Units are
// in the key names; map-frame positions are written in file coordinates (local + offset).
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/json.hpp"
#include "torrt/flightcheck/flight_check.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/planner/planner.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/sim/energy.hpp"
#include "torrt/sim/simulator.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <string>

namespace torrt {

/// [x, y, z].
Json vecJson(const Vec3& v);
/// {"min_m": [...], "max_m": [...]} of the box shifted by `offset` (local -> file frame).
Json aabbJson(const Aabb& box, const Vec3& offset);

/// The map: source, format, kind, point count, offset, bounds (file frame), cleaning counts.
Json toJson(const PointCloudMap& map, MapKind kind, const std::string& format);
Json toJson(const CleaningOptions& options);
/// What a map file said about itself: format, CRS, unit factors (applied on load), classes.
Json toJson(const RawCloud& file_info);
Json toJson(const AnalysisOptions& options);
/// The analysis, heights and the C-space in the file frame (local + offset).
Json toJson(const MapAnalysis& analysis, const Vec3& offset);
/// The RRT options, with random_steps resolved for the map kind (what the planner ran).
Json toJson(const RrtOptions& options, MapKind kind);
/// The planner's result without its path (path.csv holds paths) and without its wall time.
Json toJson(const PlanResult& result);
Json toJson(const KinematicLimits& limits);
Json toJson(const ShortcutOptions& options);
/// The smoother and every option ("smoother": kind, then the nested option groups).
Json toJson(const SmoothingOptions& options);
/// Status, lengths, duration, largest speed/accel, clearance, solver numbers, smoothing_time_s.
Json toJson(const SmoothingResult& result);
/// The flight's tracking, tilt, thrust and speed numbers.
Json toJson(const FlightMetrics& metrics);
/// Simulation options (controller rate, logging, settling, limits, integrator).
Json toJson(const SimOptions& options);
/// The vehicle model's parameters (and its largest rotor thrust).
Json toJson(const QuadrotorParams& params);
Json toJson(const ControllerOptions& options);
Json toJson(const DisturbanceOptions& options);
/// The rotor power model's parameters.
Json toJson(const PowerModel& model);
/// Energy, mean and peak power, duration.
Json toJson(const EnergyUse& energy);
Json toJson(const WindEnvelope& envelope);
/// The check: status, message, margin, worst clearance, and every round's flights (positions in
/// file coordinates: local + offset).
Json toJson(const FlightCheckResult& result, const Vec3& offset);

}  // namespace torrt
