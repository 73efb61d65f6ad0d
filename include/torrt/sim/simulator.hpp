#pragma once
// Closed-loop flight simulation: the controller (control/) runs at a fixed rate, its rotor
// commands are held constant (zero-order hold) while CVODE integrates the plant (dynamics/) to
// the next controller tick. The result says why the flight stopped, when, and carries a log.
//
// Numerics: the integration runs in a frame shifted to the trajectory's first position, so large
// map coordinates (UTM, ~5e6 m) do not eat the integrator's tolerances; the log is in the
// trajectory's own frame. With restart_each_tick the quaternion is renormalised at every tick
// (a projection step); without it the state is left to the integrator, whose history must stay
// consistent with it; the model and the controller read the quaternion normalised, so a slow
// drift of its norm changes no force or attitude.
#include "torrt/control/controller.hpp"
#include "torrt/dynamics/quadrotor.hpp"
#include "torrt/sim/disturbance.hpp"
#include "torrt/sim/integrator.hpp"
#include "torrt/sim/reference.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace torrt {

enum class SimStatus {
  Completed,         ///< flew the trajectory plus the settle time
  Diverged,          ///< tracking error or attitude beyond the limits, or a non-finite state
  IntegratorFailed,  ///< CVODE reported a failure (message carries CVODE's text)
};
std::string toString(SimStatus s);

struct SimOptions {
  double controller_rate_hz = 500.0;   ///< controller (and zero-order-hold) rate
  double settle_time_s = 2.0;          ///< hover at the last point after the trajectory ends
  double max_position_error_m = 20.0;  ///< |p - p_des| beyond this -> Diverged
  double max_tilt_rad = 1.4;           ///< tilt beyond this (~80 deg) -> Diverged
  IntegratorOptions integrator;        ///< CVODE method and tolerances
  /// The zero-order-hold input jumps at every tick; CVODE always stops exactly there
  /// (CVodeSetStopTime). true: also re-initialise it (CVodeReInit, restart at order 1, quaternion
  /// renormalised). false (default): keep the multistep history across the jump and let CVODE's
  /// error control absorb it. Measured (docs/benchmarks.md): false is ~3x faster and, on a 60 s
  /// 5 m/s flight, closer to a tight-tolerance reference (3e-5 m vs 1e-3 m at rel_tol 1e-6),
  /// because restarts force many low-order steps.
  bool restart_each_tick = false;
  DisturbanceOptions disturbances;  ///< all off by default
  /// Log every n-th controller tick (the first and last ticks are always logged). Metrics are
  /// computed on every tick regardless.
  int log_every_n_ticks = 1;
  void validate() const;  ///< throws InvalidArgument naming the bad field
};

/// One logged controller tick.
struct FlightSample {
  double t_s = 0.0;
  QuadState state;    ///< true plant state (trajectory frame)
  FlatState desired;  ///< eq. 5 at t
  Vec3 euler_des_rad{Vec3::Zero()};
  Wrench wrench_cmd;                  ///< F, M of eqs. 10-11 (after thrust saturation)
  Vec4 rotor_cmd_N{Vec4::Zero()};     ///< per-rotor commands after mixing and saturation
  Vec4 rotor_thrust_N{Vec4::Zero()};  ///< actual rotor thrusts (differ with motor dynamics)
  Vec3 wind_w_mps{Vec3::Zero()};
};

/// Summary numbers over every controller tick.
struct FlightMetrics {
  double rms_position_error_m = 0.0;
  double max_position_error_m = 0.0;
  double max_tilt_rad = 0.0;
  double max_thrust_N = 0.0;  ///< largest collective thrust command
  double max_rotor_thrust_N = 0.0;
  double final_position_error_m = 0.0;  ///< |p(end) - p_des(end)|, p_des(end) = the last trajectory point
  double max_speed_mps = 0.0;
  std::uint64_t saturated_ticks = 0;
  std::uint64_t ticks = 0;
};

struct SimResult {
  SimStatus status = SimStatus::Completed;
  double time_reached_s = 0.0;
  std::string message;
  std::vector<FlightSample> log;
  FlightMetrics metrics;
  long integrator_steps = 0;
  long rhs_evaluations = 0;
  bool ok() const { return status == SimStatus::Completed; }
};

/// Flies `reference` from its start (at the first point with its velocity, attitude by flatness
/// from its acceleration and yaw, zero body rates) with `plant` as the true vehicle and a
/// controller that believes
/// mismatchedModel(plant, options.disturbances). Throws InvalidArgument on bad options;
/// numerical trouble is a status.
SimResult simulateFlight(const QuadrotorParams& plant, const ControllerOptions& controller,
                         const TrajectoryReference& reference, const SimOptions& options = {});

}  // namespace torrt
