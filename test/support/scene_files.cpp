#include "support/scene_files.hpp"

#include "support/process.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace torrt::test {

std::vector<ScenePoint> pillarWallScene() {
  std::vector<ScenePoint> pts;
  for (double x = 0; x <= 60; x += 0.5)
    for (double y = 0; y <= 30; y += 0.5) pts.push_back({x, y, 0});
  for (double y = 0; y <= 30; y += 0.5) {
    if (y > 13 && y < 17) continue;  // the gap
    for (double z = 0.5; z <= 12; z += 0.5) {
      pts.push_back({30, y, z});
      pts.push_back({31, y, z});
    }
  }
  return pts;
}

std::string sceneXyz(const std::vector<ScenePoint>& pts, double metres_per_unit, int digits) {
  std::string s;
  char b[128];
  for (const ScenePoint& p : pts) {
    std::snprintf(b, sizeof b, "%.*f %.*f %.*f\n", digits, p.x / metres_per_unit, digits, p.y / metres_per_unit, digits,
                  p.z / metres_per_unit);
    s += b;
  }
  return s;
}

std::vector<ScenePoint> csvPoints(const std::string& file, int skip) {
  std::vector<ScenePoint> out;
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const char* c = line.c_str();
    for (int k = 0; k < skip && c; ++k) {
      c = std::strchr(c, ',');
      if (c) ++c;
    }
    ScenePoint p{};
    if (c && std::sscanf(c, "%lf,%lf,%lf", &p.x, &p.y, &p.z) == 3) out.push_back(p);
  }
  return out;
}

double bruteSegmentClearance(const std::vector<ScenePoint>& path, const std::vector<ScenePoint>& pts) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const ScenePoint a = path[i], b = path[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z, len2 = dx * dx + dy * dy + dz * dz;
    for (const ScenePoint& q : pts) {
      double t = len2 > 0 ? ((q.x - a.x) * dx + (q.y - a.y) * dy + (q.z - a.z) * dz) / len2 : 0.0;
      t = std::min(1.0, std::max(0.0, t));
      const double ex = a.x + t * dx - q.x, ey = a.y + t * dy - q.y, ez = a.z + t * dz - q.z;
      best = std::min(best, ex * ex + ey * ey + ez * ez);
    }
  }
  return std::sqrt(best);
}

std::string lastErrorLine(const std::string& err, const std::string& app) {
  std::istringstream in(err);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind(app + ":", 0) == 0) last = line;
  return last;
}

std::string quinticTrajectoryCsv(double T, const ScenePoint& a, const ScenePoint& b, double rate_hz, double yaw_rad) {
  std::string s = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_radps\n";
  const int n = static_cast<int>(std::lround(T * rate_hz));
  const double d[3] = {b.x - a.x, b.y - a.y, b.z - a.z};
  char buf[512];
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n, u = t / T;
    const double S = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    const double Sd = (30 * u * u - 60 * std::pow(u, 3) + 30 * std::pow(u, 4)) / T;
    const double Sdd = (60 * u - 180 * u * u + 120 * std::pow(u, 3)) / (T * T);
    std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,0\n", t, a.x + d[0] * S,
                  a.y + d[1] * S, a.z + d[2] * S, d[0] * Sd, d[1] * Sd, d[2] * Sd, d[0] * Sdd, d[1] * Sdd, d[2] * Sdd,
                  yaw_rad);
    s += buf;
  }
  return s;
}

}  // namespace torrt::test
