#pragma once
// Writers for a simulated flight (docs/flight.md): flight.csv and the SVG plots (flight.json's
// metrics are toJson(FlightMetrics), report_json.hpp). Every writer is deterministic: the same
// SimResult gives the same bytes.
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/io/svg.hpp"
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

/// The highest map point of each cell of a square grid over the map's xy bounds, in the file
/// frame (x0, y0 and the values include the map's offset); at most max_cells cells along the
/// longer side. Cells without points are NaN. Label "map height [m]".
SvgRaster mapHeightRaster(const PointCloudMap& map, int max_cells = 200);

/// For each station (file frame), the z (file frame) of the highest map point within horizontal
/// distance radius_m of it; NaN where there is none.
std::vector<double> mapProfile(const PointCloudMap& map, const std::vector<Vec3>& stations_file, double radius_m);

/// The plots: top_view.svg (x-y), side_view.svg (horizontal distance along the track vs z) and
/// tracking_error.svg (|p - p_des| over time); planned (desired) dashed, flown solid. With a map,
/// the top view draws the map's height raster (mapHeightRaster) under the paths, and the side
/// view the map's profiles along the planned track (mapProfile within safe_distance_m, dark, and
/// within 3 x safe_distance_m, light) and the band planned z +- safe_distance_m (the S tube).
std::vector<std::pair<std::string, std::string>> flightPlots(const SimResult& result,
                                                             const PointCloudMap* map = nullptr,
                                                             double safe_distance_m = 0.0);

}  // namespace torrt
