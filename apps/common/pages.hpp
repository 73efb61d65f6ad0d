#pragma once
// The apps' scene.html and flight.html pages: what each shows, built from the library's results
// and drawn by the library's viewer (torrt/io/scene_html.hpp).
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/io/scene_html.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/planner/planner.hpp"
#include "torrt/sim/simulator.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <optional>
#include <string>
#include <vector>

namespace torrt::cli {

/// One plan as torrt_plan reports it (local frame, clearances exact under the map's rule).
struct PlanPage {
  const PointCloudMap* map = nullptr;
  const SceneCloud* cloud = nullptr;  ///< the map's points as decimateScene gives them (shared with scene.ply)
  const MapAnalysis* analysis = nullptr;
  const PlanResult* plan = nullptr;
  const SmoothingResult* smoothing = nullptr;
  std::string planner;
  double rrt_clearance_m = 0.0, waypoint_clearance_m = 0.0, trajectory_clearance_m = 0.0;
  std::vector<SceneHtmlZone> zones;      ///< keep-out zones of the run, local frame (drawn orange)
  std::vector<SceneHtmlFlight> flights;  ///< check flights of the run, local frame (time slider)
};

/// scene.html: the map coloured by height, the RRT path red, the waypoints blue, the trajectory
/// green (as in scene.ply), start and goal, the plan's numbers, and the run's keep-out zones and
/// check flights if it has any.
std::string planSceneHtml(const PlanPage& page);

/// flight.html: the map (if any), the planned trajectory green, the flown path coloured by its
/// tracking error and replayed by the time slider, start and goal, the flight's numbers and
/// `extra` (e.g. which map, the clearance report) after them. Positions of `result` are in the
/// file frame.
std::string flightSceneHtml(const SimResult& result, const PointCloudMap* map, const std::string& title,
                            const std::vector<SceneHtmlStat>& extra);

/// The map a torrt_plan output folder was planned on, for torrt_fly's page and plots when it is
/// given no --map: plan.json's map source (the embedded campus is generated again; a file is
/// loaded if it still exists) and its safe distance S. Display only: no clearance is computed
/// from it. `map` is null if the folder has no plan.json or its map cannot be had; `note` says
/// which map it is or why there is none.
struct PlanFolderMap {
  MapPtr map;
  double safe_distance_m = 0.0;
  std::string note;
};
PlanFolderMap planFolderMap(const std::string& plan_dir);

/// The --map-offset the plan in `plan_dir` (its plan.json `mission.map_offset_m`) was made with;
/// none when the folder has no plan.json or the plan used none.
std::optional<Vec3> planFolderMapOffset(const std::string& plan_dir);

/// "%.2f" of v followed by unit (" m", " s", ...): the pages' number format.
std::string fixed2(double v, const char* unit = "");

}  // namespace torrt::cli
