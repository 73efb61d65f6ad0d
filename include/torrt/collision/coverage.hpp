#pragma once
// What the scan covers. A point cloud says nothing where it has no points: outside its
// footprint, and inside it wherever a tile is missing, a flight strip was not flown or a download
// failed. Planning must not take such an area for free space.
//
// The rule (docs/reliability.md "Holes in the map"): the map's x-y box is cut into cells of
// `cell_m`; a cell is empty when no point falls in it. An empty area that holds a square of side
// `max_gap_m` is a hole: the union of every all-empty square of that side is unknown space, at
// every height. Smaller empty areas are what a scan leaves between its points (a sparse strip, a
// dark roof, a pond) and count as scanned. Water and glass return nothing either, so a lake or a
// glass hall wider than max_gap_m is a hole too: a user who knows such an area is open says so
// (torrt_plan --holes free).
//
// Holes enter the checker as keep-out prisms (collision/zones.hpp), the rectangles of
// CoverageReport::holes, so a path keeps S from them as from the map.
#include "torrt/collision/zones.hpp"
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstddef>
#include <vector>

namespace torrt {

struct CoverageOptions {
  double max_gap_m = 20.0;  ///< an empty square of this side is a hole
  double cell_m = 0.0;      ///< the grid's cell; 0: max_gap_m / 8
  void validate() const;    ///< throws InvalidArgument naming the bad field
};

struct CoverageReport {
  double cell_m = 0.0;
  double max_gap_m = 0.0;
  std::size_t cells_x = 0, cells_y = 0;
  std::size_t empty_cells = 0;  ///< cells with no point
  /// The holes as disjoint x-y rectangles (local frame; z is every height), row runs of hole
  /// cells merged down the rows.
  std::vector<Aabb> holes;
  double hole_area_m2 = 0.0;
  Aabb largest;  ///< the largest rectangle (empty if none)
};

/// The holes of `points` (local frame) inside their own x-y box.
CoverageReport findCoverageHoles(const std::vector<Vec3f>& points, const CoverageOptions& options = {});

/// The holes as keep-out prisms of every height, named "hole N".
std::vector<PrismZone> holeZones(const CoverageReport& report);

}  // namespace torrt
