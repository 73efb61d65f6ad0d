#pragma once
// Reading trajectory.csv (the desired state of paper eq. 5, written by torrt_plan / the smoother),
// through the column table of trajectory_csv.hpp. Columns are found by name in the header (any
// order, extra columns ignored). t_s, positions, velocities and accelerations are required;
// yaw_rad and yaw_rate_radps default to 0 when absent.
// Blank lines and lines starting with '#' are skipped. Times must increase strictly.
#include "torrt/io/trajectory_csv.hpp"
#include "torrt/trajectory/flat_state.hpp"

#include <string>
#include <vector>

namespace torrt {

/// Parses the text of a trajectory file. Throws IoError with a one-line message naming
/// `source_name`, the line, the column and the offending value (missing column, wrong field
/// count, not a finite number, time not increasing, no data rows).
std::vector<FlatState> parseTrajectoryCsv(const std::string& text, const std::string& source_name);

/// Reads and parses a file (IoError if missing or unreadable).
std::vector<FlatState> readTrajectoryCsv(const std::string& path);

}  // namespace torrt
