#pragma once
// The files each app writes, in one place: the writers use these names, --help lists them, and
// README.md's output lists copy them.
#include <string>
#include <vector>

namespace torrt::cli {

namespace out {
// torrt_plan
inline constexpr const char* kPathCsv = "path.csv";              ///< certified waypoints, file frame
inline constexpr const char* kTrajectoryCsv = "trajectory.csv";  ///< sampled trajectory, file frame
inline constexpr const char* kPlanJson = "plan.json";            ///< map, analysis, parameters, result, timing
inline constexpr const char* kScenePly = "scene.ply";          ///< map grey, RRT path red, waypoints blue, flown green
inline constexpr const char* kSceneHtml = "scene.html";        ///< the same scene in a self-contained browser page
inline constexpr const char* kAnalysisJson = "analysis.json";  ///< --analyze-only: the map and its analysis
// torrt_plan, when the map's CRS is known (--crs or the map file): docs/missions.md
inline constexpr const char* kMissionPlan = "mission.plan";            ///< QGroundControl plan (JSON)
inline constexpr const char* kMissionWaypoints = "mission.waypoints";  ///< QGC WPL 110 text
inline constexpr const char* kPathGeoJson = "path.geojson";            ///< RFC 7946 path, waypoints, zones
inline constexpr const char* kPathKml = "path.kml";                    ///< KML 2.2 path, waypoints, zones
// torrt_fly
inline constexpr const char* kFlightCsv = "flight.csv";
inline constexpr const char* kFlightJson = "flight.json";
inline constexpr const char* kFlightHtml = "flight.html";  ///< the flight replayed in a browser page
inline constexpr const char* kTopViewSvg = "top_view.svg";
inline constexpr const char* kSideViewSvg = "side_view.svg";
inline constexpr const char* kTrackingErrorSvg = "tracking_error.svg";
// torrt_bench
inline constexpr const char* kResultsCsv = "results.csv";
inline constexpr const char* kResultsJson = "results.json";
inline constexpr const char* kSummaryMd = "summary.md";
inline constexpr const char* kAnytimeMd = "anytime.md";
inline constexpr const char* kAnytimeCsv = "anytime.csv";
inline constexpr const char* kBackendsMd = "backends.md";
inline constexpr const char* kWarframeCsv = "warframe.csv";
inline constexpr const char* kWarframeMd = "warframe.md";
/// The planner-comparison time chart of one query set ("open" or "low").
std::string timeChartSvg(const std::string& set);
}  // namespace out

struct OutputFileInfo {
  std::string app;      ///< torrt_plan, torrt_fly, torrt_bench
  std::string name;     ///< file name inside the output directory
  std::string meaning;  ///< one line
};

/// Every output file of every app.
const std::vector<OutputFileInfo>& outputFiles();
/// The names `app` writes, in table order.
std::vector<std::string> outputNames(const std::string& app);
/// The "outputs:" section of an app's --help.
std::string outputsHelp(const std::string& app);
/// One run per output directory (README "Outputs in DIR"). After a run committed `written` into
/// `dir`, every output name of the apps in `owned` that it did not write is removed from `dir`,
/// except the names in `keep` (outputs of the same run, still valid). Files whose names no app
/// lists are never touched. torrt_plan owns the names of torrt_plan and torrt_fly (a plan and the
/// flights of its trajectory are one run); torrt_fly owns its own. Returns the names removed;
/// throws IoError naming the file if one cannot be removed.
std::vector<std::string> removeStaleOutputs(const std::string& dir, const std::vector<std::string>& owned,
                                            const std::vector<std::string>& written,
                                            const std::vector<std::string>& keep = {});
/// True if the file `dir`/`name` exists and starts with `prefix` (an output of the same map and
/// analysis: plan.json and analysis.json both begin with the version, the map and the analysis).
bool outputStartsWith(const std::string& dir, const std::string& name, const std::string& prefix);

/// "DIR/{a, b, c}" for a summary line.
std::string wroteLine(const std::string& dir, const std::vector<std::string>& names);

}  // namespace torrt::cli
