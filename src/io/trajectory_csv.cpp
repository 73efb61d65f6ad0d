#include "torrt/io/trajectory_csv.hpp"

#include "torrt/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace torrt {

namespace {

// Fixed 6 decimals; values that round to zero print as 0.000000 (never "-0.000000").
void appendNumber(std::string& out, double v) {
  if (std::abs(v) < 5e-7) v = 0.0;
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%.6f", v);
  out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

}  // namespace

const char* trajectoryCsvHeader() {
  return "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps";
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
  const auto samples = trajectory.sample(1.0 / rate_hz);
  out.reserve(out.size() + samples.size() * 130);
  for (const auto& s : samples) {
    const Vec3 p = s.p + offset;
    const double row[12] = {s.t_s, p.x(), p.y(), p.z(), s.v.x(), s.v.y(), s.v.z(),
                            s.a.x(), s.a.y(), s.a.z(), s.yaw_rad, s.yaw_rate_radps};
    for (int k = 0; k < 12; ++k) {
      if (k) out += ',';
      appendNumber(out, row[k]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace torrt
