// The wind-envelope flight check and the still-air estimate: what they measure agrees with
// independent flights and a brute-force clearance, a margin is found where a weak controller
// needs one, and a limit is said as such.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"

#include "torrt/analysis/map_analysis.hpp"
#include "torrt/collision/checker_options.hpp"
#include "torrt/core/error.hpp"
#include "torrt/flightcheck/flight_check.hpp"
#include "torrt/map/scene_generator.hpp"
#include "torrt/sim/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace torrt {
namespace {

namespace fs = std::filesystem;

struct Planned {
  PlanResult plan;
  SmoothingResult smoothed;
};

Planned planOn(const CheckerPtr& checker, const Vec3& start, const Vec3& goal, const RrtOptions& ro,
               const SmoothingOptions& so) {
  TargetRrt planner(checker, ro);
  Planned p;
  p.plan = planner.solve(start, goal);
  EXPECT_TRUE(p.plan.solved()) << p.plan.message;
  if (p.plan.solved()) p.smoothed = smoothPath(p.plan.path, *checker, so);
  return p;
}

/// The flown positions of a flight of `trajectory` in wind, with the model's controller.
Path flownPath(const Trajectory& trajectory, const FlightModel& model, const Vec3& wind, double gusts,
               std::uint64_t seed, SimResult* out = nullptr) {
  SimOptions sim = model.sim;
  sim.disturbances.wind_w_mps = wind;
  sim.disturbances.gust_intensity_mps = gusts;
  sim.disturbances.seed = seed;
  const SimResult r = simulateFlight(model.vehicle, model.controller,
                                     SampledTrajectory(trajectory.sample(1.0 / model.sample_rate_hz)), sim);
  EXPECT_TRUE(r.ok()) << r.message;
  Path p;
  for (const FlightSample& s : r.log) p.push_back(s.state.p_w_m);
  if (out) *out = r;
  return p;
}

/// A controller that tracks badly in wind: soft gains, no observer (a vehicle torrt does not fly
/// by default, so that the check has something to correct).
FlightModel sloppyModel() {
  FlightModel m;
  m.controller.gains.kp_pos_per_s2 = Vec3(1.0, 1.0, 1.5);
  m.controller.gains.kv_pos_per_s = Vec3(1.6, 1.6, 2.0);
  m.controller.observer_bandwidth_radps = 0.0;
  return m;
}

/// Flat ground (80 x 40 m) and a 20 m wall along x at y = 22 from x0 to x1; S = 2 m, StepSize 4 m.
struct WallScene {
  MapPtr map;
  MapAnalysis analysis;
  CheckerPtr checker;
};
WallScene wallScene(double x0, double x1) {
  std::vector<Vec3> pts;
  for (double x = 0; x <= 80; x += 0.5)
    for (double y = 0; y <= 40; y += 0.5) pts.emplace_back(x, y, 0.0);
  for (double x = x0; x <= x1; x += 0.5)
    for (double z = 0; z <= 20; z += 0.5) pts.emplace_back(x, 22.0, z);
  WallScene w;
  w.map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "wall");
  AnalysisOptions ao;
  ao.step_size_m = 4.0;
  ao.safe_distance_m = 2.0;
  ao.ceiling_m = 20.0;
  w.analysis = analyzeMap(*w.map, ao);
  EXPECT_TRUE(w.analysis.ok) << w.analysis.failure;
  w.checker = makeKdTreeChecker(w.map, checkerOptions(w.analysis));
  return w;
}

TEST(FlightCheck, CalmEnvelopePassesWithoutMarginAndMeasuresTheTruth) {
  const auto checker = test::campusChecker();
  const auto map = test::campusMap();
  RrtOptions ro;
  ro.step_size_m = 5.0;
  ro.seed = 3;
  const auto q = campusPresets().front();
  const Planned p = planOn(checker, map->toLocal(q.start), map->toLocal(q.goal), ro, SmoothingOptions{});
  ASSERT_FALSE(p.smoothed.trajectory.empty()) << p.smoothed.message;
  FlightCheckOptions o;
  o.envelope.wind_mps = 5.0;
  o.envelope.gust_intensity_mps = 1.5;
  o.envelope.directions = 4;
  const FlightCheckResult r = flightCheck(p.plan, p.smoothed, checker, *map, ro, SmoothingOptions{}, o);
  ASSERT_TRUE(r.passed()) << r.message;
  EXPECT_EQ(r.margin_m, 0.0);
  ASSERT_EQ(r.rounds.size(), 1u);
  ASSERT_EQ(r.rounds[0].flights.size(), 4u);
  // Each reported flight clearance is the brute-force distance of that flight (flown again here,
  // independently of the check, with the same wind and seed).
  for (const CheckFlight& f : r.rounds[0].flights) {
    const Path flown = flownPath(p.smoothed.trajectory, o.model, f.wind_w_mps, o.envelope.gust_intensity_mps, f.seed);
    // Samples every 2 cm (and at the log's vertices): the minimum over them is at most 1 cm above
    // the exact distance of the polyline (1-Lipschitz), never below it.
    const double brute = test::bruteMinClearance(map->points(), MapKind::Airborne, flown, 0.02, 8.0);
    EXPECT_LE(f.min_clearance_m, brute + 1e-9) << "wind " << f.wind_w_mps.transpose();
    EXPECT_GE(f.min_clearance_m, brute - 0.01 - 1e-9) << "wind " << f.wind_w_mps.transpose();
    EXPECT_GE(f.min_clearance_m, checker->safeDistance());
  }
  // Deterministic.
  const FlightCheckResult again = flightCheck(p.plan, p.smoothed, checker, *map, ro, SmoothingOptions{}, o);
  EXPECT_EQ(again.worst_clearance_m, r.worst_clearance_m);
}

TEST(FlightCheck, AWeakTrackerGetsAMarginThatHoldsInOtherWinds) {
  // On a map whose wall the straight line grazes, a sloppy controller in 10 m/s wind flies
  // closer than S; the check re-plans with a margin until its flights keep S, and flights in
  // winds it never tried (other directions and seeds) keep S too, by brute force.
  const WallScene w = wallScene(30.0, 50.0);
  const MapPtr& map = w.map;
  const MapAnalysis& an = w.analysis;
  const CheckerPtr& checker = w.checker;
  RrtOptions ro;
  ro.step_size_m = an.step_size_m;
  ro.seed = 2;
  const Vec3 start(5.0, 19.9, 8.0), goal(75.0, 19.9, 8.0);  // 2.1 m from the wall's plane
  SmoothingOptions so;
  so.limits.max_speed_mps = 6.0;
  const Planned p = planOn(checker, start, goal, ro, so);
  ASSERT_FALSE(p.smoothed.trajectory.empty()) << p.smoothed.message;
  FlightCheckOptions o;
  o.model = sloppyModel();
  o.envelope.wind_mps = 10.0;
  o.envelope.gust_intensity_mps = 2.0;
  o.envelope.directions = 4;
  o.max_rounds = 6;
  o.max_margin_m = 3.0;
  const FlightCheckResult r = flightCheck(p.plan, p.smoothed, checker, *map, ro, so, o);
  ASSERT_GE(r.rounds.size(), 2u) << "the sloppy controller kept S at once: the test exercises nothing; " << r.message;
  EXPECT_LT(r.rounds[0].worst_clearance_m, an.safe_distance_m);
  ASSERT_TRUE(r.passed()) << toString(r.status) << ": " << r.message;
  EXPECT_GT(r.margin_m, 0.0);
  EXPECT_GE(r.worst_clearance_m, an.safe_distance_m);
  // The returned path and trajectory are certified at S + margin by the raised checker.
  const CollisionChecker wide = checker->inflated(r.margin_m);
  for (std::size_t i = 0; i + 1 < r.plan.path.size(); ++i)
    EXPECT_TRUE(wide.checkSegment(r.plan.path[i], r.plan.path[i + 1]).free);
  EXPECT_TRUE(r.smoothing.certified);
  // Other winds, other seeds: brute force on every flight.
  for (const double deg : {22.5, 112.5, 202.5, 292.5}) {
    const double a = deg * kPi / 180.0;
    const Path flown = flownPath(r.smoothing.trajectory, o.model, 10.0 * Vec3(std::cos(a), std::sin(a), 0.0), 2.0,
                                 static_cast<std::uint64_t>(100 + deg));
    // Every 2 cm: the exact distance is at least the sampled minimum less 1 cm.
    const double brute = test::bruteMinClearance(map->points(), MapKind::Airborne, flown, 0.02, 8.0);
    EXPECT_GE(brute - 0.01, an.safe_distance_m) << "wind direction " << deg << " deg";
  }
}

TEST(FlightCheck, AnEndpointWithoutTheMarginIsSaidNotHidden) {
  // The start sits 2.05 m from the wall with S = 2: a margin above 0.05 m cannot hold there, and
  // the check says so instead of moving the start.
  const WallScene w = wallScene(0.0, 80.0);
  const MapPtr& map = w.map;
  const MapAnalysis& an = w.analysis;
  const CheckerPtr& checker = w.checker;
  RrtOptions ro;
  ro.step_size_m = an.step_size_m;
  const Vec3 start(5.0, 19.95, 8.0), goal(75.0, 19.95, 8.0);
  SmoothingOptions so;
  so.limits.max_speed_mps = 6.0;
  const Planned p = planOn(checker, start, goal, ro, so);
  ASSERT_FALSE(p.smoothed.trajectory.empty()) << p.smoothed.message;
  FlightCheckOptions o;
  o.model = sloppyModel();
  o.envelope.wind_mps = 10.0;
  o.envelope.gust_intensity_mps = 2.0;
  o.envelope.directions = 4;
  const FlightCheckResult r = flightCheck(p.plan, p.smoothed, checker, *map, ro, so, o);
  ASSERT_EQ(r.status, FlightCheckStatus::ReplanFailed) << r.message;
  EXPECT_NE(r.message.find("the start does not have the clearance"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("2.05"), std::string::npos) << r.message;
  EXPECT_LT(r.worst_clearance_m, an.safe_distance_m);  // the truth of what was flown
}

TEST(FlightCheck, BadOptionsAreNamed) {
  FlightCheckOptions o;
  o.envelope.directions = 0;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("directions"), std::string::npos);
  }
  o = FlightCheckOptions{};
  o.envelope.wind_mps = std::nan("");
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = FlightCheckOptions{};
  o.max_rounds = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

TEST(FlightEstimate, StillAirEnergyIsTheFlightsRotorPower) {
  // Hover-equivalent check: a trajectory that holds one point for 10 s draws the hover power of
  // the model for 10 s plus the settle time (momentum theory, computed here by hand).
  PolyPiece piece;
  piece.duration_s = 10.0;
  piece.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 2);
  piece.coeffs.col(0) = Vec3(1.0, 2.0, 10.0);
  const Trajectory t({piece}, YawMode::Fixed);
  FlightModel m;
  const FlightEstimate e = estimateFlight(t, m);
  ASSERT_TRUE(e.flight.ok()) << e.flight.message;
  const PowerModel& pm = m.power;
  const double T = m.vehicle.mass_kg * m.vehicle.gravity_mps2 / 4.0;
  const double A = kPi * pm.rotor_radius_m * pm.rotor_radius_m;
  const double P =
      4.0 * std::pow(T, 1.5) / (pm.figure_of_merit * pm.drive_efficiency * std::sqrt(2.0 * pm.air_density_kgpm3 * A)) +
      pm.avionics_W;
  const double duration = 10.0 + m.sim.settle_time_s;
  EXPECT_NEAR(e.energy.duration_s, duration, 0.011);
  EXPECT_NEAR(e.energy.mean_power_W, P, 0.01 * P);
  EXPECT_NEAR(e.energy.energy_Wh, P * duration / 3600.0, 0.01 * P * duration / 3600.0);
}

TEST(FlightCheckCli, PlanJsonGivesTheStillAirEnergyTorrtFlyMeasures) {
  const std::string dir = test::tempDir("fc_energy");
  const auto plan =
      test::runCommand("'" TORRT_BINARY_DIR "/apps/torrt_plan' --max-time 600 --preset 1 --quiet --out '" + dir + "'");
  ASSERT_EQ(plan.code, 0) << plan.err;
  const auto fly = test::runCommand("'" TORRT_BINARY_DIR "/apps/torrt_fly' --trajectory '" + dir + "' --quiet");
  ASSERT_EQ(fly.code, 0) << fly.err;
  const std::string pj = test::slurp(dir + "/plan.json"), fj = test::slurp(dir + "/flight.json");
  const auto number = [](const std::string& json, const std::string& after, const std::string& key) {
    const std::size_t a = json.find("\"" + after + "\"");
    const std::size_t k = json.find("\"" + key + "\"", a == std::string::npos ? 0 : a);
    if (a == std::string::npos || k == std::string::npos) return std::nan("");
    return std::stod(json.substr(json.find(':', k) + 1));
  };
  const double planned = number(pj, "still_air_flight", "energy_Wh");
  const double flown = number(fj, "energy", "energy_Wh");
  ASSERT_TRUE(std::isfinite(planned) && std::isfinite(flown)) << pj.substr(0, 300);
  // torrt_fly flies trajectory.csv (rounded to 0.1 mm): the same energy to well under 0.1 %.
  EXPECT_NEAR(planned, flown, 1e-3 * flown);
  EXPECT_NE(pj.find("\"not_flight_checked\""), std::string::npos);
}

TEST(FlightCheckCli, AhnLowAltitudeFlightsKeepSInWindsTheCheckNeverFlew) {
  // Planned with an 8 m/s + 2.5 m/s envelope (directions 0, 45, ... deg, gust seeds 5..12); flown
  // by torrt_fly in calm air, 5 + 1.5 and 8 + 2.5 from directions and with seeds the check never
  // used; every flight.csv checked by brute force against every map point and its column.
  TORRT_REQUIRE_REAL_MAPS();
  const std::string map_path = test::dataFile("ahn3_delft_merged.ply");
  TORRT_REQUIRE_DATA_FILE("ahn3_delft_merged.ply");
  const MapPtr map = test::realMap("ahn3_delft_merged.ply");
  ASSERT_TRUE(map);
  struct Query {
    const char* start;
    const char* goal;
    const char* ceiling;
  };
  const Query queries[] = {{"190.8,91.3,12.89", "78.8,224.3,7.89", "13.394"},
                           {"157.350,87.118,7.327", "3.999,135.013,12.408", "13.6"}};
  struct Wind {
    double wind, gust, deg;
    int seed;
  };
  const std::vector<Wind> all = {{0.0, 0.0, 0.0, 1}, {5.0, 1.5, 22.5, 101}, {8.0, 2.5, 292.5, 202}};
  int qi = 0;
  for (const Query& q : queries) {
    // Every wind on the first query; the strongest on the second.
    const std::vector<Wind> winds = qi == 0 ? all : std::vector<Wind>{all.back()};
    const std::string dir = test::tempDir("fc_ahn") + "/q" + std::to_string(qi++);
    const auto plan =
        test::runCommand("'" TORRT_BINARY_DIR "/apps/torrt_plan' --max-time 600 --map '" + map_path + "' --start " +
                         q.start + " --goal " + q.goal + " --seed 5 --step-size 5 --safe-dist 3 --ceiling " +
                         q.ceiling + " --wind-envelope 8 --gust-intensity 2.5 --quiet --out '" + dir + "'");
    ASSERT_EQ(plan.code, 0) << plan.err;
    for (const auto& w : winds) {
      const double a = w.deg * kPi / 180.0;
      std::ostringstream cmd;
      cmd << "'" TORRT_BINARY_DIR "/apps/torrt_fly' --trajectory '" << dir << "' --map '" << map_path
          << "' --safe-dist 3 --wind " << w.wind * std::cos(a) << "," << w.wind * std::sin(a) << ",0 --gust-intensity "
          << w.gust << " --seed " << w.seed << " --quiet --out '" << dir << "/w" << w.seed << "'";
      const auto fly = test::runCommand(cmd.str());
      ASSERT_EQ(fly.code, 0) << cmd.str() << "\n" << fly.err;
      const std::string fj = test::slurp(dir + "/w" + std::to_string(w.seed) + "/flight.json");
      const std::size_t k = fj.find("\"final_position_error_m\"");
      ASSERT_NE(k, std::string::npos);
      EXPECT_LE(std::stod(fj.substr(fj.find(':', k) + 1)), 0.3);
      // flight.csv: t_s, x_m, y_m, z_m, ... in the file frame.
      std::istringstream csv(test::slurp(dir + "/w" + std::to_string(w.seed) + "/flight.csv"));
      std::string line;
      std::getline(csv, line);
      Path flown;
      while (std::getline(csv, line)) {
        std::istringstream row(line);
        std::string c;
        double v[4];
        for (double& x : v) {
          std::getline(row, c, ',');
          x = std::stod(c);
        }
        flown.push_back(map->toLocal(Vec3(v[1], v[2], v[3])));
      }
      ASSERT_GT(flown.size(), 100u);
      // Samples every 2 cm: the exact distance is at least their minimum less 1 cm; flight.csv
      // rounds positions to 0.1 mm.
      const double brute = test::bruteMinClearance(map->points(), MapKind::Airborne, flown, 0.02, 6.0);
      EXPECT_GE(brute - 0.01 - 1e-4, 3.0) << q.start << " wind " << w.wind << " from " << w.deg << " deg";
    }
  }
}

}  // namespace
}  // namespace torrt
