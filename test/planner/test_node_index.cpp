// The planner's nearest-node index against a linear scan: the same node (lowest index on ties)
// for random trees, duplicates and queries far outside, at every size while the tree grows.
#include "planner/node_index.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

using torrt::Rng;
using torrt::Vec3;

namespace {
int linearNearest(const std::vector<Vec3>& pts, const Vec3& q) {
  int best_i = 0;
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float dx = float(pts[i].x()) - float(q.x()), dy = float(pts[i].y()) - float(q.y()),
                dz = float(pts[i].z()) - float(q.z());
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < best) {
      best = d2;
      best_i = static_cast<int>(i);
    }
  }
  return best_i;
}
}  // namespace

TEST(NodeIndex, MatchesALinearScanWhileGrowing) {
  Rng rng(17);
  torrt::detail::NodeIndex index;
  std::vector<Vec3> pts;
  int checked = 0;
  for (int n = 0; n < 9000; ++n) {
    // A tree-like cloud: mostly near an earlier node, sometimes anywhere; some exact duplicates.
    Vec3 p = uniformVec(rng, Vec3(0, 0, 0), Vec3(300, 200, 20));
    if (!pts.empty() && rng.uniform() < 0.7) {
      const Vec3& base = pts[static_cast<std::size_t>(rng.uniform(0, double(pts.size()) - 1e-9))];
      p = rng.uniform() < 0.05 ? base : Vec3(base + uniformVec(rng, Vec3(-5, -5, -1), Vec3(5, 5, 1)));
    }
    pts.push_back(p);
    index.add(p);
    ASSERT_EQ(index.size(), pts.size());
    // Every size up to 3000; then every 10th, into the regime where rebuilds follow 4 sqrt(n).
    if (n >= 3000 && n % 10 != 0) continue;
    for (int k = 0; k < 4; ++k) {
      Vec3 q = uniformVec(rng, Vec3(-50, -50, -10), Vec3(350, 250, 30));
      if (k == 0) q = pts[static_cast<std::size_t>(rng.uniform(0, double(pts.size()) - 1e-9))];  // exactly on a node
      ASSERT_EQ(index.nearest(q), linearNearest(pts, q)) << "n = " << pts.size() << ", query " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12000 + 600 * 4);
}

TEST(NodeIndex, AllPointsEqualPicksTheFirst) {
  torrt::detail::NodeIndex index;
  for (int i = 0; i < 200; ++i) index.add(Vec3(1, 2, 3));
  EXPECT_EQ(index.nearest(Vec3(5, 5, 5)), 0);
  EXPECT_EQ(index.nearest(Vec3(1, 2, 3)), 0);
}
