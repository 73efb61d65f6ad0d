#pragma once
// The small survey scene the app tests plan and fly over, written as text map files, and the
// readers and brute-force distance they check outputs with.
#include <string>
#include <vector>

namespace torrt::test {

struct ScenePoint {
  double x, y, z;
};

/// A 60 m x 30 m floor (z = 0, every 0.5 m) and a wall of two rows of pillars across x = 30..31,
/// 12 m high, with a gap at y in (13, 17).
std::vector<ScenePoint> pillarWallScene();
/// "x y z" lines of `pts` divided by metres_per_unit (a map in other units), with `digits` decimals.
std::string sceneXyz(const std::vector<ScenePoint>& pts, double metres_per_unit = 1.0, int digits = 4);
/// The points of a CSV output after its header line: columns skip .. skip+2 of each row
/// (path.csv: skip 0; flight.csv, whose first column is t: skip 1).
std::vector<ScenePoint> csvPoints(const std::string& file, int skip = 0);
/// The least distance from the polyline to any of `pts`, by scanning them all.
double bruteSegmentClearance(const std::vector<ScenePoint>& path, const std::vector<ScenePoint>& pts);
/// A rest-to-rest quintic from a to b over T s, sampled at rate_hz, in trajectory.csv's format
/// (constant yaw).
std::string quinticTrajectoryCsv(double T, const ScenePoint& a, const ScenePoint& b, double rate_hz = 50.0,
                                 double yaw_rad = 0.0);
/// The last line of `err` that begins with "<app>:".
std::string lastErrorLine(const std::string& err, const std::string& app);

}  // namespace torrt::test
