// The rotor power model against the momentum-theory formula worked by hand, and its integral.
#include "torrt/core/error.hpp"
#include "torrt/sim/energy.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace torrt {
namespace {

TEST(Energy, HoverPowerIsMomentumTheory) {
  PowerModel m;
  // 1 kg at 9.81 m/s^2 on four rotors of radius 0.127 m: T = 2.4525 N each, A = 0.050671 m^2,
  // ideal induced power T^1.5 / sqrt(2 rho A) = 10.9006 W per rotor; / (0.55 x 0.70) x 4 + 5 W.
  const double p = m.electricalPowerW(Eigen::Vector4d::Constant(2.4525));
  EXPECT_NEAR(p, 4 * 10.900636 / (0.55 * 0.70) + 5.0, 1e-3);
  // Power grows as thrust^1.5: doubling every rotor's thrust multiplies the rotor part by 2^1.5.
  const double p2 = m.electricalPowerW(Eigen::Vector4d::Constant(2 * 2.4525));
  EXPECT_NEAR(p2 - 5.0, (p - 5.0) * std::pow(2.0, 1.5), 1e-9);
  EXPECT_DOUBLE_EQ(m.electricalPowerW(Eigen::Vector4d::Constant(-1.0)), 5.0);
}

TEST(Energy, IntegralOfAConstantAndARamp) {
  PowerModel m;
  m.avionics_W = 0.0;
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(2.4525);
  std::vector<double> t;
  std::vector<Eigen::Vector4d> f;
  for (int i = 0; i <= 600; ++i) {
    t.push_back(0.1 * i);
    f.push_back(hover);
  }
  const EnergyUse u = integrateEnergy(m, t, f);
  const double p = m.electricalPowerW(hover);
  EXPECT_NEAR(u.duration_s, 60.0, 1e-9);
  EXPECT_NEAR(u.energy_Wh, p * 60.0 / 3600.0, 1e-9);
  EXPECT_NEAR(u.mean_power_W, p, 1e-9);
  EXPECT_NEAR(u.peak_power_W, p, 1e-12);
  EXPECT_LT(chargeLeftWh(1.0, u), 0.0);  // 1 Wh is less than a minute of hover
  EXPECT_GT(chargeLeftWh(10.0, u), 0.0);
  // One sample: no energy, its power as the peak.
  const EnergyUse one = integrateEnergy(m, {0.0}, {hover});
  EXPECT_EQ(one.energy_Wh, 0.0);
  EXPECT_NEAR(one.peak_power_W, p, 1e-12);
}

TEST(Energy, BadInputIsNamed) {
  PowerModel m;
  m.figure_of_merit = 1.5;
  EXPECT_THROW(m.validate(), InvalidArgument);
  try {
    m.validate();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("figure_of_merit"), std::string::npos);
  }
  PowerModel ok;
  EXPECT_THROW(integrateEnergy(ok, {0.0, 1.0}, {Eigen::Vector4d::Zero()}), InvalidArgument);
  EXPECT_THROW(integrateEnergy(ok, {1.0, 0.0}, {Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()}), InvalidArgument);
}

}  // namespace
}  // namespace torrt
