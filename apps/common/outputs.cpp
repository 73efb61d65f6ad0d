#include "common/outputs.hpp"

#include "torrt/core/error.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace torrt::cli {

std::string out::timeChartSvg(const std::string& set) { return "time_" + set + ".svg"; }

const std::vector<OutputFileInfo>& outputFiles() {
  static const std::vector<OutputFileInfo> table = {
      {"torrt_plan", out::kPathCsv, "the certified waypoints x_m,y_m,z_m (file frame)"},
      {"torrt_plan", out::kTrajectoryCsv, "the smoothed trajectory sampled at --sample-rate (file frame)"},
      {"torrt_plan", out::kPlanJson, "map, analysis, parameters, result, smoothing and timing"},
      {"torrt_plan", out::kScenePly,
       "the map in grey with the RRT path, the waypoints and the trajectory (double x, y, z, file frame)"},
      {"torrt_plan", out::kSceneHtml,
       "the same scene in one offline browser page: map coloured by height, paths, numbers"},
      {"torrt_plan", out::kAnalysisJson, "with --analyze-only: the map and its analysis"},
      {"torrt_plan", out::kMissionPlan,
       "with a known CRS: the QGroundControl mission (takeoff, waypoints, land/RTL, geofence)"},
      {"torrt_plan", out::kMissionWaypoints, "with a known CRS: the same mission as QGC WPL 110 text"},
      {"torrt_plan", out::kPathGeoJson, "with a known CRS: path, waypoints and zones, RFC 7946 GeoJSON"},
      {"torrt_plan", out::kPathKml, "with a known CRS: path, waypoints and zones, KML 2.2"},
      {"torrt_fly", out::kFlightCsv, "the flown and the desired state over time"},
      {"torrt_fly", out::kFlightJson, "status, parameters, simulation, metrics, clearance, timing"},
      {"torrt_fly", out::kFlightHtml,
       "offline browser page: the flown path coloured by tracking error over the map, time slider"},
      {"torrt_fly", out::kTopViewSvg, "x-y plot of the planned and the flown path over the map's height raster"},
      {"torrt_fly", out::kSideViewSvg, "distance along the track vs z over the map's profile, with the S band"},
      {"torrt_fly", out::kTrackingErrorSvg, "|p - p_des| over time"},
      {"torrt_bench", out::kResultsCsv, "planner comparison: one row per run"},
      {"torrt_bench", out::kResultsJson, "every mode: arguments, options and results"},
      {"torrt_bench", out::kSummaryMd, "planner comparison: the summary table"},
      {"torrt_bench", out::timeChartSvg("open"), "planner comparison: median time per planner, open set"},
      {"torrt_bench", out::timeChartSvg("low"), "planner comparison: median time per planner, low-altitude set"},
      {"torrt_bench", out::kAnytimeMd, "with --anytime: best length over time, table"},
      {"torrt_bench", out::kAnytimeCsv, "with --anytime: best length over time, every improvement"},
      {"torrt_bench", out::kBackendsMd, "--compare-backends: the backend table"},
      {"torrt_bench", out::kWarframeCsv, "--warframe: one row per problem"},
      {"torrt_bench", out::kWarframeMd, "--warframe: the summary table"},
  };
  return table;
}

std::vector<std::string> outputNames(const std::string& app) {
  std::vector<std::string> names;
  for (const auto& f : outputFiles())
    if (f.app == app) names.push_back(f.name);
  return names;
}

std::string outputsHelp(const std::string& app) {
  std::string s = "outputs (in --out DIR):\n";
  for (const auto& f : outputFiles()) {
    if (f.app != app) continue;
    std::string left = "  " + f.name;
    left.resize(std::max<std::size_t>(left.size() + 1, 22), ' ');
    s += left + f.meaning + "\n";
  }
  return s;
}

std::vector<std::string> removeStaleOutputs(const std::string& dir, const std::vector<std::string>& owned,
                                            const std::vector<std::string>& written,
                                            const std::vector<std::string>& keep) {
  namespace fs = std::filesystem;
  auto listed = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  std::vector<std::string> removed;
  for (const auto& f : outputFiles()) {
    if (!listed(owned, f.app) || listed(written, f.name) || listed(keep, f.name) || listed(removed, f.name)) continue;
    const fs::path p = fs::path(dir) / f.name;
    std::error_code ec;
    if (!fs::is_regular_file(fs::symlink_status(p, ec))) continue;  // absent (or not a file torrt wrote)
    if (!fs::remove(p, ec) || ec) throw IoError("cannot remove the stale output '" + p.string() + "': " + ec.message());
    removed.push_back(f.name);
  }
  return removed;
}

bool outputStartsWith(const std::string& dir, const std::string& name, const std::string& prefix) {
  std::ifstream in(std::filesystem::path(dir) / name, std::ios::binary);
  if (!in) return false;
  std::string head(prefix.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(prefix.size()));
  return static_cast<std::size_t>(in.gcount()) == prefix.size() && head == prefix;
}

std::string wroteLine(const std::string& dir, const std::vector<std::string>& names) {
  std::string s = dir + "/{";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s + "}";
}

}  // namespace torrt::cli
