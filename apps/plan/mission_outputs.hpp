#pragma once
// torrt_plan's geo-referenced missions (docs/missions.md): the mission flags, the map's CRS (from
// --crs or from the map file), start and goal given as WGS84, the margin the exported legs keep,
// and the four mission files written next to path.csv.
//
// The margin. An autopilot flies the straight legs between the exported waypoints, calls a
// waypoint reached anywhere within its acceptance radius r and turns toward the next one; the
// leg it flies from there stays within r of the certified leg. Its position estimate is off by
// up to the GNSS uncertainty u, and the lon/lat it was given by up to the accuracy a that PROJ
// states for the operation. So the certified legs must keep S + r + u + a from the map for the
// vehicle to keep S: when a CRS is known, torrt_plan plans with that inflated safe distance and
// plan.json's "mission" object says so.
#include "common/cli.hpp"

#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/json.hpp"
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/geo/crs.hpp"
#include "torrt/geo/geofence.hpp"
#include "torrt/geo/mission.hpp"
#include "torrt/io/files.hpp"
#include "torrt/io/map_io.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <optional>
#include <string>
#include <vector>

namespace torrt::cli {

/// The mission flags, appended to torrt_plan's own.
std::vector<FlagSpec> withMissionFlags(std::vector<FlagSpec> flags);

struct MissionSettings {
  std::string crs;                       ///< --crs (empty: the map file's, if it states one)
  std::optional<Vec3> map_offset;        ///< --map-offset: added to the map file's coordinates
  bool lonlat = false;                   ///< --coords lonlat: --start/--goal are lon,lat,map height
  double position_uncertainty_m = 2.5;   ///< --position-uncertainty
  double acceptance_radius_m = 1.0;      ///< --acceptance-radius
  MissionEnd end = MissionEnd::Land;     ///< --mission-end land|rtl
  bool msl = false;                      ///< --altitude-frame msl (only where the datum converts)
  Autopilot autopilot = Autopilot::Px4;  ///< --autopilot px4|ardupilot|generic
  std::string geofence;                  ///< --geofence FILE.geojson (needs a CRS)
  std::optional<Vec3> home;              ///< --home: the take-off point as given (map frame or lon/lat)
};
/// Parses and range-checks the mission flags; throws UsageError naming the flag.
MissionSettings parseMissionSettings(const Args& args);

/// loadMapViews, with --map-offset added to every point before the views are built (a crop box,
/// given in the frame after the offset, is moved back to the file's frame for the read).
MapViews loadPlanMapViews(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                          const MapReadOptions& read_options, const MissionSettings& settings, RawCloud* file_info);

/// The geo side of one torrt_plan run: exists when a CRS is known.
class PlanMission {
 public:
  /// nullopt when neither --crs nor the map file gives a CRS (then --coords lonlat is a
  /// UsageError). `start_given`/`goal_given` are the --start/--goal values as given; they are
  /// converted to map metres (the map file's frame, after --map-offset) here. Throws UsageError
  /// for a CRS PROJ cannot use.
  static std::optional<PlanMission> make(const MissionSettings& settings, const RawCloud& file_info,
                                         const PointCloudMap& map, Vec3& start_given, Vec3& goal_given);

  const GeoTransform& transform() const { return transform_; }
  /// S + margin_m() is the safe distance the planner and the exported legs keep.
  double marginM() const { return margin_m_; }
  /// The checker the planner uses: the kd-tree checker over `map` with `options` (the analysis'
  /// checker options, S raised by any cleaning inflation) and the --geofence zones as obstacles,
  /// inflated by marginM(). Throws UsageError naming the zone when the start or the goal (map
  /// metres) is inside a zone or closer to it than options' S + marginM().
  CheckerPtr plannerChecker(const MapPtr& map, CheckerOptions options, const Vec3& start_m, const Vec3& goal_m) const;

  /// Sets home, the take-off point the mission's relative altitudes are measured from
  /// (analysis/ground.hpp): --home as given; else the ground class (2) of LAS `paths` around the
  /// start (re-read there with `read_options`' units); else the estimated ground of `map` around
  /// the start (local frame). Throws UsageError when no rule finds the ground or the start is not
  /// above it. Returns a one-line note for stderr: the rule, home and the start's height above it.
  std::string chooseHome(const PointCloudMap& map, const std::vector<std::string>& paths,
                         const MapReadOptions& read_options, const Vec3& start_local);

  /// Adds mission.plan, mission.waypoints, path.geojson and path.kml to `outputs` and the
  /// "mission" object to plan.json. `waypoints` are path.csv's vertices (local frame);
  /// `legs_clearance_m` their exact clearance from the map; `safe_distance_m` the analysis' S.
  /// Returns the warnings for stderr (an --altitude-frame msl that falls back to relative).
  std::vector<std::string> write(OutputSet& outputs, Json& plan, const PointCloudMap& map, const Path& waypoints,
                                 const SmoothingResult& sm, double safe_distance_m, double legs_clearance_m) const;

 private:
  PlanMission(const MissionSettings& s, GeoTransform t) : settings_(s), transform_(std::move(t)) {}
  MissionSettings settings_;
  GeoTransform transform_;
  std::vector<GeoZone> zones_;      ///< --geofence, WGS84 (for the exports)
  std::vector<MapZone> map_zones_;  ///< the same in map metres
  std::string crs_source_;          ///< "--crs" or "map file"
  Json given_ = Json::object();     ///< --start/--goal as given, with --coords lonlat
  double accuracy_m_ = 0.0;         ///< the operation's stated accuracy that enters the margin
  double margin_m_ = 0.0;
  Vec3 home_given_{Vec3::Zero()};  ///< --home converted to map metres (file frame), when given
  Vec3 home_m_{Vec3::Zero()};      ///< home, map metres (file frame): chooseHome
  std::string home_rule_;          ///< "--home", "classified" or "estimated"
  std::string home_how_;           ///< the rule's one-line description
  double start_above_home_m_ = 0.0;
};

/// The file names a mission run adds (for the summary line).
std::vector<std::string> missionOutputNames();

}  // namespace torrt::cli
