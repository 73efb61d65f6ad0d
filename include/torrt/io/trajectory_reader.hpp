#pragma once
// Reading trajectory.csv (the desired state of paper eq. 5, written by torrt_plan / the smoother):
//   t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps
// Columns are found by name in the header (any order, extra columns ignored). t_s, positions,
// velocities and accelerations are required; yaw_rad and yaw_rate_radps default to 0 when absent.
// Blank lines and lines starting with '#' are skipped. Times must increase strictly.
#include "torrt/sim/reference.hpp"

#include <string>
#include <vector>

namespace torrt {

/// The column names, in the order torrt writes them.
const std::vector<std::string>& trajectoryCsvColumns();

/// Parses the text of a trajectory file. Throws IoError with a one-line message naming
/// `source_name`, the line, the column and the offending value (missing column, wrong field
/// count, not a finite number, time not increasing, no data rows).
std::vector<ReferenceSample> parseTrajectoryCsv(const std::string& text, const std::string& source_name);

/// Reads and parses a file (IoError if missing or unreadable).
std::vector<ReferenceSample> readTrajectoryCsv(const std::string& path);

}  // namespace torrt
