// plan.json names each figure after what it measures: result.path_length_m, waypoints and
// min_clearance_m describe path.csv (the shortcut path), the raw RRT path's figures say rrt_.
// Checked against path.csv itself and against an independent brute-force clearance.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "support/process.hpp"
#include "support/scene_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {

TEST(PlanJsonNames, ResultFiguresDescribePathCsv) {
  const std::string dir = torrt::test::tempDir("plan_json_names");
  const auto r =
      torrt::test::runCommand(torrt::test::torrtPlanCommand("--preset 1 --seed 3 --quiet --out '" + dir + "'"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(torrt::test::slurp(dir + "/plan.json"));
  const nlohmann::json& res = j.at("result");
  const std::vector<torrt::test::ScenePoint> path = torrt::test::csvPoints(dir + "/path.csv", 0);
  ASSERT_GE(path.size(), 2u);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    length += std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y, path[i + 1].z - path[i].z);
  EXPECT_EQ(res.at("waypoints").get<std::size_t>(), path.size());
  EXPECT_NEAR(res.at("path_length_m").get<double>(), length, 1e-3);  // path.csv rounds to 0.1 mm
  EXPECT_GE(res.at("rrt_path_length_m").get<double>(), res.at("path_length_m").get<double>() - 1e-9);
  EXPECT_GE(res.at("rrt_waypoints").get<std::size_t>(), 2u);
  EXPECT_FALSE(res.contains("smoothed_path_length_m"));
  EXPECT_FALSE(res.contains("smoothed_waypoints"));
  // min_clearance_m is path.csv's: against the campus points by brute force (the airborne rule).
  torrt::Path p;
  for (const auto& q : path) p.push_back(torrt::Vec3(q.x, q.y, q.z));
  const double reported = res.at("min_clearance_m").get<double>();
  const double brute = torrt::test::bruteMinClearance(torrt::test::campusMap()->points(), torrt::MapKind::Airborne, p,
                                                      0.02, reported + 1.0);
  EXPECT_NEAR(reported, brute, 0.01 + 2e-4);  // samples every 0.02 m (1-Lipschitz: 0.01 m), path.csv 0.1 mm
}

}  // namespace
