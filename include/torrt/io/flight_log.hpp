#pragma once
// Writers for a simulated flight (docs/flight.md): flight.csv and the SVG plots (flight.json's
// metrics are toJson(FlightMetrics), report_json.hpp). Every writer is deterministic: the same
// SimResult gives the same bytes.
#include "torrt/sim/simulator.hpp"

#include <string>
#include <utility>
#include <vector>

namespace torrt {

/// The flight.csv header (without newline):
/// t_s, x_m,y_m,z_m (actual), xd_m,yd_m,zd_m (desired), err_m, vx_mps,vy_mps,vz_mps,
/// vxd_mps,vyd_mps,vzd_mps, qw,qx,qy,qz, roll_rad,pitch_rad,yaw_rad, p_radps,q_radps,r_radps,
/// roll_des_rad,pitch_des_rad,yaw_des_rad, F_N,Mx_Nm,My_Nm,Mz_Nm, f0_N..f3_N (commanded rotor
/// thrusts), f0_act_N..f3_act_N (actual, differ with motor dynamics), wind_x_mps,wind_y_mps,wind_z_mps
const char* flightCsvHeader();

/// One row per logged tick; numbers "%.6f" (quaternion "%.9f"), C locale.
std::string flightCsv(const SimResult& result);

/// The plots: top_view.svg (x-y), side_view.svg (horizontal distance along the track vs z) and
/// tracking_error.svg (|p - p_des| over time); planned (desired) dashed, flown solid.
std::vector<std::pair<std::string, std::string>> flightPlots(const SimResult& result);

}  // namespace torrt
