#pragma once
// Flying a planned trajectory before it leaves the planner: the still-air energy estimate, and
// the wind-envelope flight check that certifies a tracking margin.
//
// The planner certifies the clearance S for the reference; the vehicle flies off the reference
// by its tracking error. flightCheck() flies the smoothed trajectory in simulation (torrt's
// vehicle and controller model) with the mean wind of the envelope from several horizontal
// directions, with gusts, and measures each flown path's exact clearance under the map's rule.
// Where a flight comes closer than S, the path is planned and smoothed again with the required
// clearance raised by a margin (CollisionChecker::inflated: the C-space box is unchanged; the
// RRT path of the first round hugs S, so smoothing it alone cannot gain the margin) and flown
// again, until every flight keeps S or a limit is reached. The start and goal must themselves
// have the raised clearance; where they do not, the check ends with that said. The margin holds for torrt's
// model; a real autopilot tracks differently. See docs/flight.md.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/control/controller.hpp"
#include "torrt/core/types.hpp"
#include "torrt/dynamics/quadrotor.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/planner/planner.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/sim/energy.hpp"
#include "torrt/sim/simulator.hpp"
#include "torrt/smoothing/smoother.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace torrt {

/// The vehicle and how it is flown: what torrt_fly uses by default.
struct FlightModel {
  QuadrotorParams vehicle;
  ControllerOptions controller;
  SimOptions sim;                 ///< disturbances here are ignored by flightCheck (the envelope sets them)
  double sample_rate_hz = 100.0;  ///< the reference is the trajectory sampled at this rate, as trajectory.csv
  PowerModel power;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

/// The still-air flight of a trajectory: its simulation and the energy of the logged rotor thrusts
/// (the numbers torrt_fly reports for the same trajectory without wind).
struct FlightEstimate {
  SimResult flight;
  EnergyUse energy;
};
FlightEstimate estimateFlight(const Trajectory& trajectory, const FlightModel& model);

/// The winds a trajectory must be flown in: mean wind `wind_mps` from `directions` horizontal
/// directions (the i-th at first_direction_rad + i 2 pi / directions, measured from +x toward +y,
/// the direction the air moves to) times `seeds_per_direction` gust seeds.
struct WindEnvelope {
  double wind_mps = 0.0;
  double gust_intensity_mps = 0.0;  ///< per-axis gust std (DisturbanceOptions::gust_intensity_mps)
  double gust_time_constant_s = 1.0;
  int directions = 8;
  double first_direction_rad = 0.0;
  int seeds_per_direction = 1;
  std::uint64_t seed = 1;  ///< flight k (0-based) uses gust seed seed + k
  void validate() const;   ///< throws InvalidArgument naming the bad field
};

struct FlightCheckOptions {
  WindEnvelope envelope;
  FlightModel model;
  int max_rounds = 4;  ///< rounds of smoothing + flights, the first on the given trajectory
  /// The largest margin tried [m]; < 0 = S (the trajectory never has to keep more than 2 S).
  double max_margin_m = -1.0;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

/// One flight of the check, in the map's local frame.
struct CheckFlight {
  Vec3 wind_w_mps{Vec3::Zero()};
  std::uint64_t seed = 0;
  SimStatus status = SimStatus::Completed;
  std::string message;
  double min_clearance_m = 0.0;  ///< exact clearance of the flown polyline (logged samples)
  double min_clearance_t_s = 0.0;
  Vec3 min_clearance_at{Vec3::Zero()};
  double rms_error_m = 0.0;
  double max_error_m = 0.0;
  std::size_t samples_outside_map = 0;  ///< beyond the scan's footprint: clearance unknown
  /// The flown path: every logged sample (time, position, tracking error).
  std::vector<double> t_s;
  Path flown_m;
  std::vector<double> error_m;
};

struct FlightCheckRound {
  double margin_m = 0.0;  ///< the trajectory of this round was certified at S + margin_m
  std::vector<CheckFlight> flights;
  double worst_clearance_m = 0.0;
  double worst_error_m = 0.0;  ///< largest tracking error over the flights
};

enum class FlightCheckStatus {
  Passed,        ///< every flight of the last round kept S
  MarginLimit,   ///< the margin needed is above max_margin_m, or max_rounds ran out
  ReplanFailed,  ///< no path or trajectory certified at S + margin (e.g. an endpoint has less)
  FlightFailed,  ///< a flight diverged, failed to integrate or left the scanned map
};
std::string toString(FlightCheckStatus s);

struct FlightCheckResult {
  FlightCheckStatus status = FlightCheckStatus::Passed;
  double margin_m = 0.0;           ///< margin of the returned trajectory
  double worst_clearance_m = 0.0;  ///< of the returned trajectory's flights
  std::vector<FlightCheckRound> rounds;
  PlanResult plan;            ///< the returned path (the input one when not re-planned)
  SmoothingResult smoothing;  ///< the returned trajectory (the input one when not re-planned)
  std::string message;        ///< one line
  bool passed() const { return status == FlightCheckStatus::Passed; }
};

/// Flies `smoothed.trajectory` under the envelope; while a flight misses S, plans from
/// plan.path's start to its goal with `rrt` (same seed) and smooths with `smoothing`, both on
/// checker.inflated(margin), as described above. The margin of the next round is the larger of
/// the deficit added to the current margin and the largest tracking error seen, rounded up to the
/// centimetre. `plan` and `smoothed` must come from `checker`; `map` is its map (local frame).
/// Deterministic. Throws InvalidArgument on bad options or an empty path or trajectory.
FlightCheckResult flightCheck(const PlanResult& plan, const SmoothingResult& smoothed, const CheckerPtr& checker,
                              const PointCloudMap& map, const RrtOptions& rrt, const SmoothingOptions& smoothing,
                              const FlightCheckOptions& options);

}  // namespace torrt
