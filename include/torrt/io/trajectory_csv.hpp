#pragma once
// trajectory.csv: the desired state of paper eq. 5 (FlatState), one row per sample:
//   t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps
// The column table below is the one definition of that layout: the writer here and the reader
// (trajectory_reader.hpp) both go through it. Rows at t = k / rate_hz and a last row exactly at the
// end time; every number with 6 decimals ("%.6f", C locale), so the same trajectory gives the same
// bytes.
#include "torrt/core/types.hpp"
#include "torrt/trajectory/flat_state.hpp"
#include "torrt/trajectory/trajectory.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace torrt {

/// Number of trajectory.csv columns; the first kTrajectoryCsvRequiredColumns (time, position,
/// velocity, acceleration) must be present when reading, the yaw columns default to 0.
inline constexpr std::size_t kTrajectoryCsvColumnCount = 12;
inline constexpr std::size_t kTrajectoryCsvRequiredColumns = 10;

/// The column names, in the order torrt writes them.
const std::vector<std::string>& trajectoryCsvColumns();
/// The field of `state` that column `column` (< kTrajectoryCsvColumnCount) holds.
double& trajectoryCsvField(FlatState& state, std::size_t column);
double trajectoryCsvField(const FlatState& state, std::size_t column);

/// The header line (without newline): the column names joined by commas.
const std::string& trajectoryCsvHeader();

/// The whole file. `offset` is added to every position (maps in UTM are planned in a local frame:
/// pass map->offset() to write file coordinates). Throws InvalidArgument if rate_hz <= 0.
/// An empty trajectory gives the header only.
std::string trajectoryCsv(const Trajectory& trajectory, double rate_hz = 100.0, const Vec3& offset = Vec3::Zero());

}  // namespace torrt
