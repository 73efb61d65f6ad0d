#include "common/map_flags.hpp"

#include "torrt/core/error.hpp"
#include "torrt/io/report_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace torrt::cli {

std::vector<FlagSpec> mapReadFlags(bool crop_margin, const std::string& corridor_what) {
  std::vector<FlagSpec> f = {
      {"classes", "LIST", "LAS: keep only these classes, e.g. 2,6 (default: every class but noise 7, 18)"},
      {"drop-classes", "LIST", "LAS: drop these classes instead of 7,18 (none: drop nothing)"},
      {"units", "U", "m | ft | us-ft | metres per unit, for files that state no unit (PLY, PCD, XYZ; default m)"},
      {"vertical-units", "U", "the same for z (default: --units)"},
      {"crop", "X0,Y0,X1,Y1", "load only the points in this horizontal box (map frame, every height)"},
  };
  if (crop_margin)
    f.push_back({"crop-margin", "M", "load only the points within M metres (horizontally) of " + corridor_what});
  return f;
}

void rejectMapReadFlags(const Args& args, const std::string& why) {
  for (const auto& f : mapReadFlags())
    if (args.has(f.name)) throw UsageError("--" + f.name + ": " + why);
}

std::vector<std::string> mapPaths(const Args& args) { return expandMapPaths(args.all("map")); }

MapViews loadMapViewsWithOffset(const std::vector<std::string>& paths, const CleaningOptions& cleaning,
                                const MapReadOptions& read_options, const std::optional<Vec3>& offset,
                                RawCloud* file_info) {
  if (!offset) return loadMapViews(paths, cleaning, read_options, file_info);
  MapReadOptions o = read_options;
  if (!o.crop.empty()) {
    o.crop.min_m -= *offset;
    o.crop.max_m -= *offset;
  }
  RawCloud raw = readPointCloudFiles(paths, o);
  for (Vec3& p : raw.points) p += *offset;
  std::vector<Vec3> points = std::move(raw.points);
  raw.points.clear();
  if (file_info) *file_info = raw;
  std::string source;
  for (const auto& p : raw.files) source += (source.empty() ? "" : ", ") + p;
  if (points.empty())
    throw MapError(source + ": no usable points (" + std::to_string(raw.non_finite_dropped) + " non-finite dropped)");
  return makeMapViews(std::move(points), cleaning, source, raw.non_finite_dropped);
}

namespace {
double unitFlag(const Args& args, const std::string& flag) {
  if (!args.has(flag)) return 0.0;
  try {
    return parseUnitToM(args.str(flag), "--" + flag);
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
}

std::vector<std::uint8_t> classFlag(const Args& args, const std::string& flag) {
  try {
    return parseClassList(args.str(flag), "--" + flag);
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
}

std::string formatted(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
}  // namespace

MapReadOptions parseMapReadOptions(const Args& args, const std::vector<Vec3>& corridor, bool embedded_map) {
  MapReadOptions o;
  o.progress = true;  // only on a terminal (MapReadOptions::progress)
  if (embedded_map) rejectMapReadFlags(args, "applies to a --map file, not the embedded campus map");
  if (args.has("classes")) {
    o.keep_classes = classFlag(args, "classes");
    if (o.keep_classes.empty()) throw UsageError("--classes: 'none' would keep no point");
    o.classes_requested = true;
  }
  if (args.has("drop-classes")) {
    o.drop_classes = classFlag(args, "drop-classes");
    o.classes_requested = true;
  }
  o.unit_to_m = unitFlag(args, "units");
  o.vertical_unit_to_m = unitFlag(args, "vertical-units");
  if (args.has("crop") && args.has("crop-margin")) throw UsageError("--crop and --crop-margin: give one of them");
  if (args.has("crop")) {
    const std::string t = args.str("crop");
    std::vector<double> v;
    std::size_t pos = 0;
    for (;;) {
      const std::size_t comma = t.find(',', pos);
      v.push_back(parseNumber("crop", t.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (v.size() != 4 || v[0] >= v[2] || v[1] >= v[3])
      throw UsageError("--crop: '" + t + "' is not X0,Y0,X1,Y1 with X0 < X1 and Y0 < Y1");
    const double inf = std::numeric_limits<double>::infinity();
    o.crop = Aabb(Vec3(v[0], v[1], -inf), Vec3(v[2], v[3], inf));
  }
  if (args.has("crop-margin")) {
    const double m = args.num("crop-margin", 0.0);
    if (m <= 0) throw UsageError("--crop-margin: '" + args.str("crop-margin") + "' must be > 0 m");
    if (corridor.empty()) throw UsageError("--crop-margin: needs --start and --goal (or use --crop)");
    o.crop = cropBoxAround(corridor, m);
  }
  return o;
}

std::optional<Json> restrictToCrop(MapAnalysis& analysis, const PointCloudMap& map, const MapReadOptions& options,
                                   const std::vector<Vec3>& corridor, double inflation_m) {
  if (options.crop.empty() || !analysis.ok) return std::nullopt;
  // The largest clearance the run certifies (S + inflation_m) and the checker's height raster
  // cell (collision/height_field.cpp: S / 8 of the checker's own S, at least 5 cm).
  const double s = analysis.safe_distance_m + inflation_m;
  const double cell = std::max(0.05, s / 8.0);
  const double keep = s + cell;
  const Aabb plan_file = cropPlanningBox(options.crop, keep);
  const std::string flag = "--crop/--crop-margin";
  const std::string what = inflation_m > 0.0 ? "the required clearance (S " + formatted(analysis.safe_distance_m) +
                                                   " m + margin " + formatted(inflation_m) + " m) + one height cell"
                                             : "S + one height cell";
  if (plan_file.empty())
    throw UsageError(flag + ": the crop is narrower than 2 x (" + what + ") = " + formatted(2 * keep) + " m");
  for (const Vec3& p : corridor)
    if (p.x() < plan_file.min_m.x() || p.x() > plan_file.max_m.x() || p.y() < plan_file.min_m.y() ||
        p.y() > plan_file.max_m.y())
      throw UsageError(flag + ": " + formatVec(p) + " is within " + what + " (" + formatted(keep) +
                       " m) of the crop's edge; widen the crop (e.g. --crop-margin > " + formatted(keep) + ")");
  const Vec3 off = map.offset();
  Aabb& cs = analysis.cspace;
  cs.min_m.x() = std::max(cs.min_m.x(), plan_file.min_m.x() - off.x());
  cs.min_m.y() = std::max(cs.min_m.y(), plan_file.min_m.y() - off.y());
  cs.max_m.x() = std::min(cs.max_m.x(), plan_file.max_m.x() - off.x());
  cs.max_m.y() = std::min(cs.max_m.y(), plan_file.max_m.y() - off.y());
  return Json::object()
      .set("box_m", Json::array({options.crop.min_m.x(), options.crop.min_m.y(), options.crop.max_m.x(),
                                 options.crop.max_m.y()}))
      .set("keep_beyond_planning_box_m", keep)
      .set("required_clearance_m", s)
      .set("planning_box_m",
           Json::array({plan_file.min_m.x(), plan_file.min_m.y(), plan_file.max_m.x(), plan_file.max_m.y()}))
      .set("note",
           "points outside box_m were not loaded; the C-space is narrowed to planning_box_m, the largest "
           "clearance the run certifies (required_clearance_m: S, + the mission margin, + the flight check's "
           "largest margin) plus one height cell inside it, so every point a path could come within that "
           "clearance of was loaded: a reported clearance up to keep_beyond_planning_box_m is exact for the "
           "whole file, a larger one is exact for the loaded points and at least keep_beyond_planning_box_m "
           "for the whole file");
}

}  // namespace torrt::cli
