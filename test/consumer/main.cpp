// Builds against an installed torrt and plans on a tiny generated map through the public API only.
#include <torrt/torrt.hpp>

#include <iostream>

int main() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) pts.emplace_back(float(i), float(j), 0.0f);  // a flat ground plane
  auto map = torrt::PointCloudMap::fromPoints(std::move(pts), torrt::CleaningOptions{}, "consumer");
  torrt::CheckerOptions copt;
  copt.safe_distance_m = 2.0;
  copt.map_kind = torrt::MapKind::Airborne;
  copt.cspace = torrt::Aabb{{0, 0, 0}, {59, 59, 10}};
  auto checker = torrt::makeKdTreeChecker(map, copt);
  torrt::RrtOptions opt;
  opt.step_size_m = 3.0;
  opt.seed = 7;
  torrt::TargetRrt planner(checker, opt);
  auto res = planner.solve({5, 5, 5}, {50, 50, 6});
  std::cout << "status " << torrt::toString(res.status) << " waypoints " << res.path.size() << "\n";
  return res.status == torrt::PlanStatus::Solved ? 0 : 1;
}
