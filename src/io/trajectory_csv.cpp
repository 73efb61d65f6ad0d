#include "torrt/io/trajectory_csv.hpp"

#include "torrt/core/error.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace torrt {

namespace {

// The column table: name and the FlatState field it holds, in file order.
struct Column {
  const char* name;
  double& (*field)(FlatState&);
};
const std::array<Column, kTrajectoryCsvColumnCount>& columnTable() {
  static const std::array<Column, kTrajectoryCsvColumnCount> table{{
      {"t_s", [](FlatState& s) -> double& { return s.t_s; }},
      {"x_m", [](FlatState& s) -> double& { return s.p_w_m.x(); }},
      {"y_m", [](FlatState& s) -> double& { return s.p_w_m.y(); }},
      {"z_m", [](FlatState& s) -> double& { return s.p_w_m.z(); }},
      {"vx_mps", [](FlatState& s) -> double& { return s.v_w_mps.x(); }},
      {"vy_mps", [](FlatState& s) -> double& { return s.v_w_mps.y(); }},
      {"vz_mps", [](FlatState& s) -> double& { return s.v_w_mps.z(); }},
      {"ax_mps2", [](FlatState& s) -> double& { return s.a_w_mps2.x(); }},
      {"ay_mps2", [](FlatState& s) -> double& { return s.a_w_mps2.y(); }},
      {"az_mps2", [](FlatState& s) -> double& { return s.a_w_mps2.z(); }},
      {"yaw_rad", [](FlatState& s) -> double& { return s.yaw_rad; }},
      {"yaw_rate_radps", [](FlatState& s) -> double& { return s.yaw_rate_radps; }},
  }};
  return table;
}

const Column& column(std::size_t c) {
  if (c >= kTrajectoryCsvColumnCount)
    throw InvalidArgument("trajectory.csv column " + std::to_string(c) + ": there are only " +
                          std::to_string(kTrajectoryCsvColumnCount));
  return columnTable()[c];
}

// Fixed 6 decimals; values that round to zero print as 0.000000 (never "-0.000000").
void appendNumber(std::string& out, double v) {
  if (std::abs(v) < 5e-7) v = 0.0;
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.6f", v);
  out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

}  // namespace

const std::vector<std::string>& trajectoryCsvColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Column& c : columnTable()) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

double& trajectoryCsvField(FlatState& state, std::size_t c) { return column(c).field(state); }

double trajectoryCsvField(const FlatState& state, std::size_t c) {
  FlatState copy = state;
  return column(c).field(copy);
}

const std::string& trajectoryCsvHeader() {
  static const std::string header = [] {
    std::string h;
    for (const std::string& name : trajectoryCsvColumns()) h += (h.empty() ? "" : ",") + name;
    return h;
  }();
  return header;
}

std::string trajectoryCsv(const Trajectory& trajectory, double rate_hz, const Vec3& offset) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream os;
    os << "sample_rate_hz: must be > 0, got " << rate_hz;
    throw InvalidArgument(os.str());
  }
  std::string out = trajectoryCsvHeader();
  out += '\n';
  if (trajectory.empty()) return out;
  const std::vector<FlatState> samples = trajectory.sample(1.0 / rate_hz);
  out.reserve(out.size() + samples.size() * 130);
  for (FlatState s : samples) {
    s.p_w_m += offset;
    for (std::size_t c = 0; c < kTrajectoryCsvColumnCount; ++c) {
      if (c) out += ',';
      appendNumber(out, columnTable()[c].field(s));
    }
    out += '\n';
  }
  return out;
}

}  // namespace torrt
