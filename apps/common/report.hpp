#pragma once
// Human summaries of the library's results, shared by the apps (their JSON form is
// torrt/io/report_json.hpp).
#include "torrt/analysis/map_analysis.hpp"
#include "torrt/map/point_cloud_map.hpp"

namespace torrt::cli {

/// A one-screen human summary of the analysis.
std::string analysisText(const MapAnalysis& a, const PointCloudMap& map);

}  // namespace torrt::cli
