#pragma once
// scene.html: a self-contained 3D viewer page for a planning result. One HTML file holds the map
// (points coloured by height), the paths, start and goal, keep-out zones, flights replayed with a
// time slider, a legend and the key numbers. The page draws with its own small WebGL code and
// fetches nothing: it opens from disk with no network.
//
// Map points beyond SceneHtml::max_map_points are decimated on a voxel grid (decimateScenePoints);
// kept points are quantised to int16 per axis over the map's bounding box (resolution = box size /
// 65535) and embedded as base64 (8 bytes a point). Lines and flights are float32 relative to the
// box centre. With the default budget of 1,000,000 points the page stays under about 8.1 MB.
//
// Output is deterministic: the same scene gives the same bytes (no dates, timings or random ids).
#include "torrt/core/types.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace torrt {

/// Default point budget of the embedded map (8 MB of base64).
inline constexpr std::size_t kSceneHtmlMaxMapPoints = 1'000'000;

/// A polyline drawn as a thick line of one colour, e.g. the RRT path (255, 60, 60), the
/// waypoints (40, 90, 255) and the trajectory (40, 220, 40), as in scene.ply.
struct SceneHtmlPolyline {
  std::string name;  ///< legend text (any bytes; escaped in the page)
  Path points_m;     ///< local frame
  std::uint8_t r = 255, g = 60, b = 60;
};

/// A keep-out zone: a polygon in the xy plane extruded over [z_min_m, z_max_m].
struct SceneHtmlZone {
  std::string name;
  std::vector<Eigen::Vector2d> polygon_m;  ///< local frame, >= 3 vertices, closed implicitly
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

/// A flown trajectory: positions over time with one value per sample (e.g. tracking error),
/// drawn coloured by that value and replayed by the page's time slider.
struct SceneHtmlFlight {
  std::string name;
  std::vector<double> t_s;    ///< non-decreasing
  Path position_m;            ///< local frame, same length as t_s
  std::vector<double> value;  ///< same length as t_s
  std::string value_label = "tracking error [m]";
};

/// One line of the numbers panel; both strings are shown as they are.
struct SceneHtmlStat {
  std::string label;
  std::string value;
};

/// Map points as a scene shows them: decimated to a budget (decimateScene), with the cell size
/// that produced them (the typical spacing, which sets the on-screen point size) and the number
/// of points they stand for.
/// The page's encoding of a SceneCloud's points: 16 bits per axis over their box around its
/// centre, in base64, and the height range the colours span.
struct ScenePageMap {
  Vec3 origin = Vec3::Zero();  ///< the centre of the points' box, local frame
  Vec3 lo_m = Vec3::Zero(), step_m = Vec3::Ones();
  double z_lo_m = 0.0, z_hi_m = 1.0;
  std::string xyz_base64;
};

struct SceneCloud {
  std::vector<Vec3f> points_m;  ///< local frame
  double spacing_m = 1.0;
  std::size_t total = 0;  ///< points of the map they were taken from
  /// The points as the page embeds them (encodeScenePage), when encoded ahead; sceneHtml encodes
  /// them itself otherwise.
  std::shared_ptr<const ScenePageMap> page;
};

/// Sets cloud.page from cloud.points_m (nothing for no points), so that the encoding, most of a
/// page's cost for a large map, can run beside other work. The points must not change after.
void encodeScenePage(SceneCloud& cloud);

/// Everything the page shows; plain data in the map's local frame.
struct SceneHtml {
  std::string title = "torrt scene";
  std::vector<Vec3f> map_points_m;  ///< local frame
  /// When set, the map as already decimated (decimateScene) instead of map_points_m, so that a
  /// large map is neither copied nor decimated twice (scene.ply shares it); it must outlive
  /// sceneHtml().
  const SceneCloud* map_cloud = nullptr;
  Vec3 map_offset_m = Vec3::Zero();  ///< file frame minus local frame (reported, not applied)
  std::vector<SceneHtmlPolyline> polylines;
  std::optional<Vec3> start_m;
  std::optional<Vec3> goal_m;
  std::vector<SceneHtmlStat> stats;
  std::vector<SceneHtmlZone> zones;
  std::vector<SceneHtmlFlight> flights;
  std::size_t max_map_points = kSceneHtmlMaxMapPoints;  ///< decimation budget, > 0
};

/// The map points the page embeds: all of them if there are at most max_points, else one point
/// per cell of a cubic voxel grid that keeps at most max_points: the size starts at the spacing
/// a surface of max_points would have and grows, from each exact count above the budget, by what
/// a surface would need (at least 10 %). The first point of each cell in input order is kept, and
/// kept points stay in input order, so the result depends on the input only (not on the threads
/// that count). Throws InvalidArgument if max_points is 0.
std::vector<Vec3f> decimateScenePoints(const std::vector<Vec3f>& points, std::size_t max_points);
/// The same with its spacing and total (SceneHtml::map_cloud, scenePly).
SceneCloud decimateScene(const std::vector<Vec3f>& points, std::size_t max_points = kSceneHtmlMaxMapPoints);

/// The whole HTML page. Throws InvalidArgument on malformed input (a flight whose arrays differ
/// in length or whose times decrease, a zone with fewer than 3 vertices or z_max_m < z_min_m,
/// non-finite coordinates, max_map_points == 0).
std::string sceneHtml(const SceneHtml& scene);

}  // namespace torrt
