#pragma once
// trajectory.csv: the desired state of paper eq. 5 sampled at a fixed rate.
//   t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps
// Rows at t = k / rate_hz and a last row exactly at the end time; every number with 6 decimals
// ("%.6f", C locale), so the same trajectory gives the same bytes.
#include "torrt/core/types.hpp"
#include "torrt/smoothing/trajectory.hpp"

#include <string>

namespace torrt {

/// The header line (without newline).
const char* trajectoryCsvHeader();

/// The whole file. `offset` is added to every position (maps in UTM are planned in a local frame:
/// pass map->offset() to write file coordinates). Throws InvalidArgument if rate_hz <= 0.
/// An empty trajectory gives the header only.
std::string trajectoryCsv(const Trajectory& trajectory, double rate_hz = 100.0, const Vec3& offset = Vec3::Zero());

}  // namespace torrt
