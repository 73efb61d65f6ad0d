#include "torrt/flightcheck/flight_check.hpp"

#include "torrt/analysis/path_clearance.hpp"
#include "torrt/flightcheck/flown_clearance.hpp"
#include "torrt/core/error.hpp"
#include "torrt/planner/target_rrt.hpp"
#include "torrt/sim/reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

namespace torrt {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

SampledTrajectory referenceOf(const Trajectory& trajectory, double rate_hz) {
  if (trajectory.empty()) throw InvalidArgument("flight check: the trajectory is empty");
  return SampledTrajectory(trajectory.sample(1.0 / rate_hz));
}

/// The envelope's flights of one trajectory, each measured against the map.
FlightCheckRound flyEnvelope(const Trajectory& trajectory, const PointCloudMap& map, MapKind kind, const Aabb& cspace,
                             const FlightCheckOptions& o) {
  const SampledTrajectory reference = referenceOf(trajectory, o.model.sample_rate_hz);
  const WindEnvelope& e = o.envelope;
  FlightCheckRound round;
  Aabb region = cspace;
  std::uint64_t k = 0;
  for (int d = 0; d < e.directions; ++d) {
    const double a = e.first_direction_rad + 2.0 * kPi * d / e.directions;
    for (int s = 0; s < e.seeds_per_direction; ++s, ++k) {
      SimOptions sim = o.model.sim;
      sim.disturbances = DisturbanceOptions{};
      sim.disturbances.wind_w_mps = Vec3(e.wind_mps * std::cos(a), e.wind_mps * std::sin(a), 0.0);
      sim.disturbances.gust_intensity_mps = e.gust_intensity_mps;
      sim.disturbances.gust_time_constant_s = e.gust_time_constant_s;
      sim.disturbances.seed = e.seed + k;
      const SimResult r = simulateFlight(o.model.vehicle, o.model.controller, reference, sim);
      CheckFlight f;
      f.wind_w_mps = sim.disturbances.wind_w_mps;
      f.seed = sim.disturbances.seed;
      f.status = r.status;
      f.message = r.message;
      f.rms_error_m = r.metrics.rms_position_error_m;
      f.max_error_m = r.metrics.max_position_error_m;
      FlownPath fp = flownPath(r.log, Vec3::Zero(), map.bounds(), std::numeric_limits<double>::infinity());
      for (const FlightSample& smp : r.log) f.error_m.push_back((smp.state.p_w_m - smp.desired.p_w_m).norm());
      f.samples_outside_map = fp.samples_outside_map;
      region.extend(fp.flown_box);
      f.flown_m = std::move(fp.flown);
      f.t_s = std::move(fp.t_s);
      round.flights.push_back(std::move(f));
    }
  }
  // One index for every flight of the round: the C-space grown to hold all of them.
  const ClearanceIndex truth(map, kind, region);
  round.worst_clearance_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < round.flights.size(); ++i) {
    CheckFlight& f = round.flights[i];
    if (f.flown_m.empty()) continue;
    const FlownClearance c = measureFlight(truth, f.flown_m, f.t_s);
    f.min_clearance_m = c.flown.clearance_m;
    f.min_clearance_t_s = c.t_s;
    f.min_clearance_at = c.flown.at;
    round.worst_clearance_m = std::min(round.worst_clearance_m, f.min_clearance_m);
    round.worst_error_m = std::max(round.worst_error_m, f.max_error_m);
  }
  return round;
}

/// The first flight that is not a measurement of clearance (it did not complete, or left the map).
const CheckFlight* brokenFlight(const FlightCheckRound& r) {
  for (const CheckFlight& f : r.flights)
    if (f.status != SimStatus::Completed || f.samples_outside_map > 0) return &f;
  return nullptr;
}

}  // namespace

void FlightModel::validate() const {
  vehicle.validate();
  controller.validate();
  sim.validate();
  power.validate();
  if (!(sample_rate_hz > 0.0 && sample_rate_hz <= 10000.0))
    throw InvalidArgument("FlightModel: sample_rate_hz must be in (0, 10000], got " + num(sample_rate_hz));
}

void WindEnvelope::validate() const {
  if (!(wind_mps >= 0.0 && wind_mps <= 40.0))
    throw InvalidArgument("WindEnvelope: wind_mps must be in [0, 40], got " + num(wind_mps));
  if (!(gust_intensity_mps >= 0.0 && gust_intensity_mps <= 20.0))
    throw InvalidArgument("WindEnvelope: gust_intensity_mps must be in [0, 20], got " + num(gust_intensity_mps));
  if (!(gust_time_constant_s > 0.0) || !std::isfinite(gust_time_constant_s))
    throw InvalidArgument("WindEnvelope: gust_time_constant_s must be positive, got " + num(gust_time_constant_s));
  if (directions < 1 || directions > 360)
    throw InvalidArgument("WindEnvelope: directions must be in [1, 360], got " + std::to_string(directions));
  if (seeds_per_direction < 1 || seeds_per_direction > 100)
    throw InvalidArgument("WindEnvelope: seeds_per_direction must be in [1, 100], got " +
                          std::to_string(seeds_per_direction));
  if (!std::isfinite(first_direction_rad)) throw InvalidArgument("WindEnvelope: first_direction_rad must be finite");
}

void FlightCheckOptions::validate() const {
  envelope.validate();
  model.validate();
  if (max_rounds < 1 || max_rounds > 20)
    throw InvalidArgument("FlightCheckOptions: max_rounds must be in [1, 20], got " + std::to_string(max_rounds));
  if (!std::isfinite(max_margin_m))
    throw InvalidArgument("FlightCheckOptions: max_margin_m must be finite, got " + num(max_margin_m));
}

std::string toString(FlightCheckStatus s) {
  switch (s) {
    case FlightCheckStatus::Passed:
      return "passed";
    case FlightCheckStatus::MarginLimit:
      return "margin_limit";
    case FlightCheckStatus::ReplanFailed:
      return "replan_failed";
    case FlightCheckStatus::FlightFailed:
      return "flight_failed";
  }
  return "unknown";
}

FlightEstimate estimateFlight(const Trajectory& trajectory, const FlightModel& model) {
  model.validate();
  FlightEstimate e;
  SimOptions sim = model.sim;
  sim.disturbances = DisturbanceOptions{};
  e.flight = simulateFlight(model.vehicle, model.controller, referenceOf(trajectory, model.sample_rate_hz), sim);
  e.energy = flightEnergy(model.power, e.flight.log);
  return e;
}

FlightCheckResult flightCheck(const PlanResult& plan, const SmoothingResult& smoothed, const CheckerPtr& checker,
                              const PointCloudMap& map, const RrtOptions& rrt, const SmoothingOptions& smoothing,
                              const FlightCheckOptions& options) {
  options.validate();
  if (!checker) throw InvalidArgument("flightCheck: null checker");
  if (plan.path.size() < 2) throw InvalidArgument("flightCheck: the path has fewer than two points");
  if (smoothed.trajectory.empty()) throw InvalidArgument("flightCheck: the smoothed trajectory is empty");
  const double S = checker->safeDistance();
  const double max_margin = options.max_margin_m < 0.0 ? S : options.max_margin_m;
  const Vec3 start = plan.path.front(), goal = plan.path.back();
  FlightCheckResult out;
  out.plan = plan;
  out.smoothing = smoothed;
  double margin = 0.0;
  for (int k = 0; k < options.max_rounds; ++k) {
    FlightCheckRound round = flyEnvelope(out.smoothing.trajectory, map, checker->mapKind(), checker->cspace(), options);
    round.margin_m = margin;
    out.rounds.push_back(round);
    out.margin_m = margin;
    out.worst_clearance_m = round.worst_clearance_m;
    if (const CheckFlight* f = brokenFlight(round)) {
      out.status = FlightCheckStatus::FlightFailed;
      std::ostringstream os;
      os << "the flight in wind (" << num(f->wind_w_mps.x()) << ", " << num(f->wind_w_mps.y()) << ") m/s, gust seed "
         << f->seed << ", ";
      if (f->status != SimStatus::Completed)
        os << toString(f->status) << ": " << f->message;
      else
        os << "left the scanned map (" << f->samples_outside_map << " samples outside its footprint)";
      out.message = os.str();
      return out;
    }
    if (round.worst_clearance_m >= S) {
      out.status = FlightCheckStatus::Passed;
      out.message = std::to_string(round.flights.size()) + " flights kept S = " + num(S) + " m (worst " +
                    num(round.worst_clearance_m) + " m) with a margin of " + num(margin) + " m";
      return out;
    }
    // Raise the margin by what was missing, and at least to the largest tracking error seen.
    const double next =
        std::ceil(std::max(margin + (S - round.worst_clearance_m), round.worst_error_m) * 100.0) / 100.0;
    const double raised = std::max(next, margin + 0.01);
    if (raised > max_margin || k + 1 == options.max_rounds) {
      out.status = FlightCheckStatus::MarginLimit;
      out.message =
          "a flight came " + num(round.worst_clearance_m) + " m from the map (S = " + num(S) + " m) with a margin of " +
          num(margin) + " m; " +
          (raised > max_margin ? "the next margin " + num(raised) + " m is above the limit " + num(max_margin) + " m"
                               : "no rounds left (" + std::to_string(options.max_rounds) + ")");
      return out;
    }
    const auto wide = std::make_shared<const CollisionChecker>(checker->inflated(raised));
    const std::string at = "at S + " + num(raised) + " m = " + num(S + raised) + " m: ";
    RrtOptions ro = rrt;
    ro.seed = plan.seed;
    TargetRrt planner(wide, ro);
    PlanResult again = planner.solve(start, goal);
    if (!again.solved()) {
      out.status = FlightCheckStatus::ReplanFailed;
      if (again.status == PlanStatus::InvalidStart || again.status == PlanStatus::InvalidGoal) {
        const bool s = again.status == PlanStatus::InvalidStart;
        out.message = std::string("the ") + (s ? "start" : "goal") + " does not have the clearance the margin needs " +
                      at + "its clearance is " +
                      num(pathClearance(map, checker->mapKind(), Path{s ? start : goal}).clearance_m) + " m";
      } else {
        out.message = "no path " + at + again.message;
      }
      return out;
    }
    SmoothingResult sm = smoothPath(again.path, *wide, smoothing);
    if (sm.trajectory.empty() || !sm.certified || sm.fallback_used) {
      out.status = FlightCheckStatus::ReplanFailed;
      out.message = "no trajectory certified " + at + toString(sm.status) + ": " + sm.message;
      return out;
    }
    out.plan = std::move(again);
    out.smoothing = std::move(sm);
    margin = raised;
  }
  return out;  // not reached: the last round returns
}

}  // namespace torrt
