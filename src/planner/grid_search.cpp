#include "torrt/planner/grid_search.hpp"

#include "torrt/core/rng.hpp"

#include <cmath>
#include <queue>
#include <unordered_map>

namespace torrt {
namespace {
struct Key {
  int x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    return static_cast<std::size_t>((static_cast<std::int64_t>(k.x) * 73856093) ^
                                    (static_cast<std::int64_t>(k.y) * 19349663) ^
                                    (static_cast<std::int64_t>(k.z) * 83492791));
  }
};
}  // namespace

GridSearchResult gridSearch(const CollisionChecker& cc, const Vec3& start, const Vec3& goal, double cell,
                            std::size_t max_nodes) {
  GridSearchResult r;
  if (!cc.isFree(start) || !cc.isFree(goal)) return r;
  if (cc.checkSegment(start, goal).free) {
    r.found = true;
    r.path = {start, goal};
    r.length_m = (goal - start).norm();
    return r;
  }
  auto pos = [&](const Key& k) { return Vec3(start + Vec3(k.x, k.y, k.z) * cell); };
  struct Info {
    double g;
    Key parent;
    bool closed;
    bool free;
  };
  std::unordered_map<Key, Info, KeyHash> info;
  using Item = std::pair<double, Key>;
  auto cmp = [](const Item& a, const Item& b) { return a.first > b.first; };
  std::priority_queue<Item, std::vector<Item>, decltype(cmp)> open(cmp);
  const Key k0{0, 0, 0};
  info[k0] = {0.0, k0, false, true};
  open.push({(goal - start).norm(), k0});
  while (!open.empty() && r.expanded < max_nodes) {
    const Key k = open.top().second;
    open.pop();
    Info& ik = info[k];
    if (ik.closed) continue;
    ik.closed = true;
    ++r.expanded;
    const Vec3 p = pos(k);
    if ((p - goal).norm() <= 1.8 * cell && cc.checkSegment(p, goal).free) {
      Path rev{goal};
      for (Key c = k;; c = info[c].parent) {
        rev.push_back(pos(c));
        if (c == k0) break;
      }
      r.path.assign(rev.rbegin(), rev.rend());
      r.length_m = pathLength(r.path);
      r.found = true;
      return r;
    }
    const double gk = ik.g;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const Key n{k.x + dx, k.y + dy, k.z + dz};
          auto it = info.find(n);
          if (it != info.end() && (it->second.closed || !it->second.free)) continue;
          const Vec3 q = pos(n);
          if (it == info.end()) {
            const bool f = cc.isFree(q);
            it = info.emplace(n, Info{std::numeric_limits<double>::infinity(), k, false, f}).first;
            if (!f) continue;
          }
          const double g = gk + (q - p).norm();
          if (g >= it->second.g) continue;
          if (!cc.checkSegment(p, q).free) continue;
          it->second.g = g;
          it->second.parent = k;
          open.push({g + (goal - q).norm(), n});
        }
  }
  return r;
}

std::vector<Query> feasibleQueries(const CollisionChecker& cc, std::size_t count, double min_distance_m, double cell_m,
                                   std::uint64_t seed, std::size_t max_attempts) {
  Rng rng(seed);
  const Aabb& b = cc.cspace();
  auto sampleFree = [&](Vec3& out) {
    for (int i = 0; i < 1000; ++i) {
      out = uniformIn(rng, b);
      if (cc.isFree(out)) return true;
    }
    return false;
  };
  std::vector<Query> out;
  for (std::size_t a = 0; a < max_attempts && out.size() < count; ++a) {
    Query q;
    if (!sampleFree(q.start) || !sampleFree(q.goal)) break;
    if ((q.goal - q.start).norm() < min_distance_m) continue;
    const GridSearchResult g = gridSearch(cc, q.start, q.goal, cell_m);
    if (!g.found) continue;
    q.reference_length_m = g.length_m;
    out.push_back(q);
  }
  return out;
}

}  // namespace torrt
