// Rotor power by momentum theory (energy.hpp).
#include "torrt/sim/energy.hpp"

#include "torrt/core/error.hpp"
#include "torrt/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace torrt {
namespace {
void requireIn(const char* field, double v, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw InvalidArgument(std::string(field) + ": " + std::to_string(v) + " must be in " + (lo_open ? "(" : "[") +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
}  // namespace

void PowerModel::validate() const {
  requireIn("rotor_radius_m", rotor_radius_m, 0.0, 10.0, true);
  requireIn("figure_of_merit", figure_of_merit, 0.0, 1.0, true);
  requireIn("drive_efficiency", drive_efficiency, 0.0, 1.0, true);
  requireIn("air_density_kgpm3", air_density_kgpm3, 0.0, 5.0, true);
  requireIn("avionics_W", avionics_W, 0.0, 1e5, false);
}

double PowerModel::electricalPowerW(const Eigen::Vector4d& rotor_thrusts_N) const {
  const double area = 3.14159265358979323846 * rotor_radius_m * rotor_radius_m;
  const double k = 1.0 / (figure_of_merit * drive_efficiency * std::sqrt(2.0 * air_density_kgpm3 * area));
  double p = avionics_W;
  for (int i = 0; i < 4; ++i) {
    const double t = std::max(0.0, rotor_thrusts_N[i]);
    p += k * t * std::sqrt(t);
  }
  return p;
}

EnergyUse integrateEnergy(const PowerModel& model, const std::vector<double>& t_s,
                          const std::vector<Eigen::Vector4d>& rotor_thrusts_N) {
  model.validate();
  if (t_s.size() != rotor_thrusts_N.size())
    throw InvalidArgument("integrateEnergy: " + std::to_string(t_s.size()) + " times but " +
                          std::to_string(rotor_thrusts_N.size()) + " thrust samples");
  EnergyUse u;
  if (t_s.empty()) return u;
  double prev = model.electricalPowerW(rotor_thrusts_N[0]);
  u.peak_power_W = prev;
  double joules = 0.0;
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    if (!(dt >= 0.0)) throw InvalidArgument("integrateEnergy: time " + std::to_string(i) + " decreases");
    const double p = model.electricalPowerW(rotor_thrusts_N[i]);
    joules += 0.5 * (p + prev) * dt;
    u.peak_power_W = std::max(u.peak_power_W, p);
    prev = p;
  }
  u.duration_s = t_s.back() - t_s.front();
  u.energy_Wh = joules / 3600.0;
  u.mean_power_W = u.duration_s > 0.0 ? joules / u.duration_s : prev;
  return u;
}

EnergyUse flightEnergy(const PowerModel& model, const std::vector<FlightSample>& log) {
  std::vector<double> t;
  std::vector<Eigen::Vector4d> f;
  t.reserve(log.size());
  f.reserve(log.size());
  for (const FlightSample& s : log) {
    t.push_back(s.t_s);
    f.push_back(s.rotor_thrust_N);
  }
  return integrateEnergy(model, t, f);
}

}  // namespace torrt
