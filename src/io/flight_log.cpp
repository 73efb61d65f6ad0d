#include "torrt/io/flight_log.hpp"

#include "torrt/io/svg.hpp"

#include <cmath>
#include <cstdio>

namespace torrt {

namespace {

void put(std::string& out, double v, const char* fmt = "%.6f") {
  char buf[64];
  // -0.000000 and 0.000000 must not differ between runs that only differ in rounding noise sign.
  const int n = std::snprintf(buf, sizeof(buf), fmt, v);
  std::string s(buf, static_cast<std::size_t>(n));
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  if (!out.empty() && out.back() != '\n') out += ',';
  out += s;
}

void put3(std::string& out, const Vec3& v) {
  put(out, v.x());
  put(out, v.y());
  put(out, v.z());
}

}  // namespace

const char* flightCsvHeader() {
  return "t_s,x_m,y_m,z_m,xd_m,yd_m,zd_m,err_m,vx_mps,vy_mps,vz_mps,vxd_mps,vyd_mps,vzd_mps,qw,qx,qy,qz,"
         "roll_rad,pitch_rad,yaw_rad,p_radps,q_radps,r_radps,roll_des_rad,pitch_des_rad,yaw_des_rad,"
         "F_N,Mx_Nm,My_Nm,Mz_Nm,f0_N,f1_N,f2_N,f3_N,f0_act_N,f1_act_N,f2_act_N,f3_act_N,"
         "wind_x_mps,wind_y_mps,wind_z_mps";
}

std::string flightCsv(const SimResult& result) {
  std::string out = flightCsvHeader();
  out += '\n';
  out.reserve(out.size() + result.log.size() * 400);
  for (const FlightSample& s : result.log) {
    put(out, s.t_s);
    put3(out, s.state.p_w_m);
    put3(out, s.desired.p_w_m);
    put(out, (s.state.p_w_m - s.desired.p_w_m).norm());
    put3(out, s.state.v_w_mps);
    put3(out, s.desired.v_w_mps);
    const Eigen::Quaterniond q = s.state.q_wb.normalized();
    put(out, q.w(), "%.9f");
    put(out, q.x(), "%.9f");
    put(out, q.y(), "%.9f");
    put(out, q.z(), "%.9f");
    put3(out, eulerFromQuaternion(q));
    put3(out, s.state.omega_b_radps);
    put3(out, s.euler_des_rad);
    put(out, s.wrench_cmd.thrust_N);
    put3(out, s.wrench_cmd.moment_b_Nm);
    for (int i = 0; i < 4; ++i) put(out, s.rotor_cmd_N(i));
    for (int i = 0; i < 4; ++i) put(out, s.rotor_thrust_N(i));
    put3(out, s.wind_w_mps);
    out += '\n';
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> flightPlots(const SimResult& result) {
  SvgSeries plan_xy{"planned", {}, {}, "#888888", 1.5, true};
  SvgSeries fly_xy{"flown", {}, {}, "#d62728", 1.5, false};
  SvgSeries plan_side{"planned", {}, {}, "#888888", 1.5, true};
  SvgSeries fly_side{"flown", {}, {}, "#d62728", 1.5, false};
  SvgSeries err{"|p - p_des|", {}, {}, "#1f77b4", 1.5, false};
  double s_plan = 0.0, s_fly = 0.0;
  for (std::size_t i = 0; i < result.log.size(); ++i) {
    const FlightSample& f = result.log[i];
    if (i > 0) {
      const FlightSample& g = result.log[i - 1];
      s_plan += (f.desired.p_w_m - g.desired.p_w_m).head<2>().norm();
      s_fly += (f.state.p_w_m - g.state.p_w_m).head<2>().norm();
    }
    plan_xy.x.push_back(f.desired.p_w_m.x());
    plan_xy.y.push_back(f.desired.p_w_m.y());
    fly_xy.x.push_back(f.state.p_w_m.x());
    fly_xy.y.push_back(f.state.p_w_m.y());
    plan_side.x.push_back(s_plan);
    plan_side.y.push_back(f.desired.p_w_m.z());
    fly_side.x.push_back(s_fly);
    fly_side.y.push_back(f.state.p_w_m.z());
    err.x.push_back(f.t_s);
    err.y.push_back((f.state.p_w_m - f.desired.p_w_m).norm());
  }
  std::vector<std::pair<std::string, std::string>> out;
  SvgPlotOptions top;
  top.title = "Top view: planned vs flown";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.equal_aspect = true;
  out.emplace_back("top_view.svg", svgLinePlot({plan_xy, fly_xy}, top));
  SvgPlotOptions side;
  side.title = "Side view: planned vs flown";
  side.x_label = "horizontal distance along the track [m]";
  side.y_label = "z [m]";
  out.emplace_back("side_view.svg", svgLinePlot({plan_side, fly_side}, side));
  SvgPlotOptions e;
  e.title = "Position tracking error";
  e.x_label = "t [s]";
  e.y_label = "error [m]";
  out.emplace_back("tracking_error.svg", svgLinePlot({err}, e));
  return out;
}

}  // namespace torrt
