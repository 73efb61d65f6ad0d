#pragma once
// torrt_plan --waypoints: a mission through intermediate waypoints, visited in order between the
// start and the goal (docs/missions.md, "Waypoint missions"). Each leg is planned by the same
// certified planner and shortcut on its own, so every waypoint stays a vertex of path.csv; the
// legs are then smoothed into one trajectory that passes through every waypoint (no shortcut
// across a waypoint, no corner cut at one), or, with --stop-at-waypoints, that stops at each.
#include "common/cli.hpp"

#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/json.hpp"
#include "torrt/geo/crs.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/planner/planner.hpp"
#include "torrt/smoothing/smoother.hpp"

#include <optional>
#include <string>
#include <vector>

namespace torrt::cli {

/// --waypoints, --order, --return-home (appended to torrt_plan's flags by withMissionFlags).
std::vector<FlagSpec> routeFlags();

struct RouteSettings {
  std::string file;          ///< --waypoints FILE (CSV x_m,y_m,z_m, or lon,lat,alt with --coords lonlat)
  bool shortest = false;     ///< --order shortest (default: as given)
  bool return_home = false;  ///< --return-home: back to the start after the goal
  bool stops = false;        ///< --stop-at-waypoints: come to rest at every waypoint
};
RouteSettings parseRouteSettings(const Args& args);

/// Exact ordering up to this many intermediate waypoints (all permutations); a heuristic above.
inline constexpr std::size_t kExactOrderMax = 8;

class MissionRoute {
 public:
  /// nullopt without --waypoints or --return-home. Reads the file (IoError naming the file, line
  /// and value); `transform` (null without a CRS) converts lon,lat,alt rows with --coords lonlat.
  static std::optional<MissionRoute> make(const RouteSettings& settings, bool lonlat, const GeoTransform* transform);

  /// Plans every leg (local frame). Throws UsageError naming the waypoint when one is not free;
  /// returns an unsolved result naming the leg when a leg has no path. The result's path is the
  /// legs' RRT paths joined.
  PlanResult solve(Planner& planner, const CollisionChecker& checker, const PointCloudMap& map, const Vec3& start,
                   const Vec3& goal, const ShortcutOptions& shortcut);

  /// The file's waypoints in map metres (file frame), in file order (none for --return-home alone).
  const std::vector<Vec3>& waypointsFileFrame() const { return given_m_; }

  /// The legs, each shortcut on its own, joined: the path the smoother gets (every stop a vertex).
  const Path& legsPath() const { return legs_path_; }
  /// The route's trajectory: smoothPath over legsPath() with no shortcut across a stop and no
  /// corner cut (the waypoints stay vertices and the curve passes through them), or, with
  /// --stop-at-waypoints, each leg smoothed on its own (rest to rest) and the legs joined.
  SmoothingResult smooth(const CollisionChecker& checker, const SmoothingOptions& options) const;
  /// Throws std::runtime_error (internal error) unless every stop lies on `waypoints`, in order.
  void requireStopsOn(const Path& waypoints) const;
  /// plan.json's "route": the stops in flight order, the order used and why, and the legs.
  Json json(const PointCloudMap& map) const;

 private:
  RouteSettings settings_;
  std::vector<Vec3> given_m_;       ///< the file's waypoints in map metres (file frame), file order
  std::vector<std::size_t> order_;  ///< indices into given_m_, flight order
  std::string order_rule_;
  Path stops_;  ///< local frame: start, waypoints in flight order, goal (, start)
  std::vector<PlanResult> legs_;
  std::size_t merged_ = 0;             ///< zero-length legs dropped (a point repeated in a row)
  std::vector<double> leg_lengths_m_;  ///< after shortcutting
  std::vector<Path> leg_paths_;        ///< each leg after shortcutting
  Path legs_path_;
};

}  // namespace torrt::cli
