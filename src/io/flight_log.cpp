#include "torrt/io/flight_log.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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

SvgRaster mapHeightRaster(const PointCloudMap& map, int max_cells) {
  if (max_cells < 1) throw InvalidArgument("mapHeightRaster: max_cells must be >= 1, got " + std::to_string(max_cells));
  const Aabb& b = map.bounds();
  const Vec3& off = map.offset();
  const double ext = std::max({b.size().x(), b.size().y(), 1e-3});
  SvgRaster r;
  r.label = "map height [m]";
  r.cell_x = r.cell_y = ext / max_cells;
  r.nx = std::clamp(static_cast<int>(std::ceil(b.size().x() / r.cell_x)), 1, max_cells);
  r.ny = std::clamp(static_cast<int>(std::ceil(b.size().y() / r.cell_y)), 1, max_cells);
  r.x0 = b.min_m.x() + off.x();
  r.y0 = b.min_m.y() + off.y();
  r.values.assign(static_cast<std::size_t>(r.nx) * static_cast<std::size_t>(r.ny),
                  std::numeric_limits<double>::quiet_NaN());
  for (const Vec3f& p : map.points()) {
    const int ix = std::clamp(static_cast<int>((p.x() - b.min_m.x()) / r.cell_x), 0, r.nx - 1);
    const int iy = std::clamp(static_cast<int>((p.y() - b.min_m.y()) / r.cell_y), 0, r.ny - 1);
    double& v = r.values[static_cast<std::size_t>(iy) * static_cast<std::size_t>(r.nx) + static_cast<std::size_t>(ix)];
    const double z = static_cast<double>(p.z()) + off.z();
    if (!(v >= z)) v = z;  // NaN (empty) or lower
  }
  return r;
}

std::vector<double> mapProfile(const PointCloudMap& map, const std::vector<Vec3>& stations_file, double radius_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m))
    throw InvalidArgument("mapProfile: radius_m must be positive, got " + std::to_string(radius_m));
  // Points bucketed on an xy grid of cell radius_m (local frame), sorted by cell.
  const Aabb& b = map.bounds();
  const double c = radius_m;
  const auto n_of = [&](double ext) { return static_cast<std::size_t>(std::min(std::floor(ext / c) + 1.0, 1e6)); };
  std::size_t nx = n_of(b.size().x()), ny = n_of(b.size().y());
  double cell = c;
  while (nx * ny > 4'000'000) {  // a coarse grid for a radius far below the map's size
    cell *= 2.0;
    nx = static_cast<std::size_t>(std::floor(b.size().x() / cell)) + 1;
    ny = static_cast<std::size_t>(std::floor(b.size().y() / cell)) + 1;
  }
  const auto cellOf = [&](double v, double lo, std::size_t n) {
    return static_cast<std::size_t>(std::clamp(std::floor((v - lo) / cell), 0.0, static_cast<double>(n - 1)));
  };
  const std::vector<Vec3f>& pts = map.points();
  std::vector<std::size_t> start(nx * ny + 1, 0), order(pts.size());
  for (const Vec3f& p : pts) ++start[cellOf(p.y(), b.min_m.y(), ny) * nx + cellOf(p.x(), b.min_m.x(), nx) + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < pts.size(); ++i)
      order[fill[cellOf(pts[i].y(), b.min_m.y(), ny) * nx + cellOf(pts[i].x(), b.min_m.x(), nx)]++] = i;
  }
  const double r2 = radius_m * radius_m;
  std::vector<double> out;
  out.reserve(stations_file.size());
  for (const Vec3& s_file : stations_file) {
    const Vec3 s = map.toLocal(s_file);
    double best = -std::numeric_limits<double>::infinity();
    if (s.x() + radius_m >= b.min_m.x() && s.x() - radius_m <= b.max_m.x() && s.y() + radius_m >= b.min_m.y() &&
        s.y() - radius_m <= b.max_m.y()) {
      const std::size_t x_lo = cellOf(s.x() - radius_m, b.min_m.x(), nx),
                        x_hi = cellOf(s.x() + radius_m, b.min_m.x(), nx);
      const std::size_t y_lo = cellOf(s.y() - radius_m, b.min_m.y(), ny),
                        y_hi = cellOf(s.y() + radius_m, b.min_m.y(), ny);
      for (std::size_t iy = y_lo; iy <= y_hi; ++iy)
        for (std::size_t ix = x_lo; ix <= x_hi; ++ix)
          for (std::size_t k = start[iy * nx + ix]; k < start[iy * nx + ix + 1]; ++k) {
            const Vec3f& p = pts[order[k]];
            const double dx = p.x() - s.x(), dy = p.y() - s.y();
            if (dx * dx + dy * dy <= r2) best = std::max(best, static_cast<double>(p.z()));
          }
    }
    out.push_back(std::isfinite(best) ? best + map.offset().z() : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> flightPlots(const SimResult& result, const PointCloudMap* map,
                                                             double safe_distance_m) {
  SvgSeries plan_xy{"planned", {}, {}, "#2b4fc4", 1.5, true, "", 1.0};
  SvgSeries fly_xy{"flown", {}, {}, "#d62728", 1.5, false, "", 1.0};
  SvgSeries plan_side{"planned", {}, {}, "#2b4fc4", 1.5, true, "", 1.0};
  SvgSeries fly_side{"flown", {}, {}, "#d62728", 1.5, false, "", 1.0};
  SvgSeries err{"|p - p_des|", {}, {}, "#1f77b4", 1.5, false, "", 1.0};
  std::vector<Vec3> stations;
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
    stations.push_back(f.desired.p_w_m);
  }
  std::vector<std::pair<std::string, std::string>> out;
  SvgPlotOptions top;
  top.title = "Top view: planned vs flown";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.equal_aspect = true;
  if (map) top.raster = mapHeightRaster(*map);
  out.emplace_back("top_view.svg", svgLinePlot({plan_xy, fly_xy}, top));
  SvgPlotOptions side;
  side.title = "Side view: planned vs flown";
  side.x_label = "horizontal distance along the track [m]";
  side.y_label = "z [m]";
  std::vector<SvgSeries> side_series;
  if (map && safe_distance_m > 0.0 && !stations.empty()) {
    side.title = "Side view: planned vs flown over the map profile";
    const std::vector<double> profile = mapProfile(*map, stations, safe_distance_m);
    const std::vector<double> wide = mapProfile(*map, stations, 3.0 * safe_distance_m);
    // The ground of the plot: below the lowest profile point and the lowest planned point - S.
    double base = std::numeric_limits<double>::infinity();
    for (double z : wide)
      if (std::isfinite(z)) base = std::min(base, z);
    for (double z : plan_side.y) base = std::min(base, z - safe_distance_m);
    for (double z : fly_side.y) base = std::min(base, z);
    base -= 2.0;
    // A profile as a filled area down to the base (no point within the radius: the base).
    const auto area = [&](const std::string& label, const std::vector<double>& z, const char* fill, double opacity) {
      SvgSeries a{label, {}, {}, fill, 0.0, false, fill, opacity};
      a.x.push_back(plan_side.x.front());
      a.y.push_back(base);
      for (std::size_t i = 0; i < z.size(); ++i) {
        a.x.push_back(plan_side.x[i]);
        a.y.push_back(std::isfinite(z[i]) ? z[i] : base);
      }
      a.x.push_back(plan_side.x.back());
      a.y.push_back(base);
      return a;
    };
    const SvgSeries wide_area = area("map: highest point within 3 S", wide, "#cdc3b4", 1.0);
    const SvgSeries ground = area("map: highest point within S", profile, "#8c7b66", 1.0);
    SvgSeries band{"planned z \u00b1 S", {}, {}, "#2b4fc4", 0.0, false, "#2b4fc4", 0.18};
    for (std::size_t i = 0; i < plan_side.x.size(); ++i) {
      band.x.push_back(plan_side.x[i]);
      band.y.push_back(plan_side.y[i] + safe_distance_m);
    }
    for (std::size_t i = plan_side.x.size(); i-- > 0;) {
      band.x.push_back(plan_side.x[i]);
      band.y.push_back(plan_side.y[i] - safe_distance_m);
    }
    side_series.push_back(wide_area);
    side_series.push_back(ground);
    side_series.push_back(band);
  }
  side_series.push_back(plan_side);
  side_series.push_back(fly_side);
  out.emplace_back("side_view.svg", svgLinePlot(side_series, side));
  SvgPlotOptions e;
  e.title = "Position tracking error";
  e.x_label = "t [s]";
  e.y_label = "error [m]";
  out.emplace_back("tracking_error.svg", svgLinePlot({err}, e));
  return out;
}

}  // namespace torrt
