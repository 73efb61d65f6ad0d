#pragma once
// The map-reading flags every app that loads a survey shares: tiles (--map repeated or a
// directory), LAS classes, units for formats without metadata, and the corridor crop.
#include "common/cli.hpp"

#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/json.hpp"
#include "torrt/io/map_io.hpp"

#include <optional>
#include <vector>

namespace torrt::cli {

/// --classes, --drop-classes, --units, --vertical-units, --crop, and --crop-margin where the app
/// has a corridor to centre it (`crop_margin`; `corridor_what` names it in the flag's help).
std::vector<FlagSpec> mapReadFlags(
    bool crop_margin = true,
    const std::string& corridor_what = "the box of start, goal and every --waypoints waypoint");

/// Throws UsageError "--FLAG: `why`" for the first of mapReadFlags() given (e.g. without --map).
void rejectMapReadFlags(const Args& args, const std::string& why);

/// The read options those flags ask for. `corridor` (start, goal, waypoints, or a trajectory's
/// samples; file frame) centres --crop-margin. Throws UsageError naming the flag and the value.
MapReadOptions parseMapReadOptions(const Args& args, const std::vector<Vec3>& corridor, bool embedded_map);

/// loadMapViews, with `offset` (--map-offset) added to every point before the views are built (a
/// crop box, given in the frame after the offset, is moved back to the file's frame for the read).
MapViews loadMapViewsWithOffset(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                                const MapReadOptions& read_options, const std::optional<Vec3>& offset,
                                RawCloud* file_info);

/// The map files of --map (files and directories, in the order given).
std::vector<std::string> mapPaths(const Args& args);

/// With a crop, the analysis' C-space is narrowed to cropPlanningBox: the largest clearance the
/// run certifies (S + `inflation_m`: a voxel inflation, a mission margin, a flight check's margin)
/// plus one height cell inside the crop. Throws UsageError if that box is empty or leaves out one
/// of `corridor`. Returns the crop's JSON record (none without a crop).
std::optional<Json> restrictToCrop(MapAnalysis& analysis, const PointCloudMap& map, const MapReadOptions& options,
                                   const std::vector<Vec3>& corridor, double inflation_m = 0.0);

}  // namespace torrt::cli
