#pragma once
// Electrical power and energy of a multirotor from its rotor thrusts.
//
// Model (momentum theory with a figure of merit): a rotor of disc area A = pi R^2 producing thrust
// T in air of density rho needs the ideal induced power T^1.5 / sqrt(2 rho A); the shaft power is
// that divided by the figure of merit FM (profile losses), and the electrical power that divided
// by the drive efficiency eta (motor and ESC). A constant avionics draw is added:
//   P = sum_i T_i^1.5 / (FM eta sqrt(2 rho A)) + P_avionics.
// It is the hover model applied at each instant: it ignores the induced-velocity change of climb,
// descent and forward flight (forward flight needs less induced power than hover, so the estimate
// errs high in cruise). The defaults describe a 1 kg, 450 mm-class quadrotor with 10" propellers
// (FM 0.55 and a 70 % drive are typical of small propellers and hobby motors): hovering at 2.45 N
// per rotor draws 118 W. Calibrate figure_of_merit and drive_efficiency against a logged hover
// for a real vehicle.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace torrt {

struct PowerModel {
  double rotor_radius_m = 0.127;     ///< 10" propellers
  double figure_of_merit = 0.55;     ///< FM in (0, 1]
  double drive_efficiency = 0.70;    ///< motor x ESC, in (0, 1]
  double air_density_kgpm3 = 1.225;  ///< ISA sea level
  double avionics_W = 5.0;           ///< flight controller, GNSS, radio
  void validate() const;             ///< throws InvalidArgument naming the bad field and value

  /// Electrical power [W] for the four rotor thrusts [N] (negative thrusts count as zero).
  double electricalPowerW(const Eigen::Vector4d& rotor_thrusts_N) const;
};

struct EnergyUse {
  double energy_Wh = 0.0;
  double mean_power_W = 0.0;  ///< energy / duration
  double peak_power_W = 0.0;
  double duration_s = 0.0;
};

/// Trapezoidal integral of the power over samples at times t_s (non-decreasing) with the rotor
/// thrusts at each. Fewer than two samples give zero energy (and their power as the peak).
/// Throws InvalidArgument when the sizes differ or the times decrease.
EnergyUse integrateEnergy(const PowerModel& model, const std::vector<double>& t_s,
                          const std::vector<Eigen::Vector4d>& rotor_thrusts_N);

struct FlightSample;  // sim/simulator.hpp
/// The energy of a simulated flight: integrateEnergy over its logged samples' rotor thrusts.
EnergyUse flightEnergy(const PowerModel& model, const std::vector<FlightSample>& log);

/// Whether a battery with `battery_Wh` of usable charge covers `use`; the charge left [Wh]
/// (negative when it would be emptied).
inline double chargeLeftWh(double battery_Wh, const EnergyUse& use) { return battery_Wh - use.energy_Wh; }

}  // namespace torrt
