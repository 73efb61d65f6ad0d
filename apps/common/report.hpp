#pragma once
// JSON views of the library's result structs, shared by the apps.
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/core/json.hpp"
#include "torrt/map/point_cloud_map.hpp"
#include "torrt/planner/planner.hpp"

namespace torrt::cli {

Json vecJson(const Vec3& v);
Json aabbJson(const Aabb& box, const Vec3& offset);
Json mapJson(const PointCloudMap& map, MapKind kind, const std::string& format);
Json analysisJson(const MapAnalysis& a, const Vec3& offset);
/// A one-screen human summary of the analysis.
std::string analysisText(const MapAnalysis& a, const PointCloudMap& map);

}  // namespace torrt::cli
