#pragma once
// An OctoMap backend (a DistanceBackend) for the map-representation comparison: the cloud is
// inserted into an octomap::OcTree at a chosen resolution and the clearance is the distance to
// the nearest occupied leaf centre minus half that leaf's diagonal, a certified lower bound of the
// distance to the points (every point lies inside its leaf). The checker adds the airborne
// column rule.
//
// The nearest-leaf search expands a box around the query (OctoMap's bounding-box leaf
// iterator) until a leaf is found inside it or the box reaches `search_cap_m`; beyond the cap
// the answer is the cap itself (still a lower bound). No OctoMap type appears in this header.
#include "torrt/collision/collision_checker.hpp"

#include <cstddef>
#include <memory>

namespace torrt {

struct OctomapOptions {
  double resolution_m = 0.25;  ///< leaf edge of the octree [m]
  double search_cap_m = 0.0;   ///< clearance cap / largest search box half-width; 0 = auto (4 S)
  void validate() const;       ///< throws InvalidArgument naming the bad field
};

/// A CollisionChecker over the octree, with its statistics (memoryBytes() is octomap's own
/// estimate, OcTree::memoryUsage).
class OctomapChecker : public CollisionChecker {
 public:
  OctomapChecker(CollisionChecker checker, std::size_t leaf_count, double resolution_m)
      : CollisionChecker(std::move(checker)), leaf_count_(leaf_count), resolution_m_(resolution_m) {}
  std::size_t leafCount() const { return leaf_count_; }  ///< leaves after pruning
  double resolution() const { return resolution_m_; }

 private:
  std::size_t leaf_count_;
  double resolution_m_;
};

/// Builds the octree from the map's points (local frame). Throws InvalidArgument for a null map or
/// bad options.
std::shared_ptr<const OctomapChecker> makeOctomapChecker(MapPtr map, const CheckerOptions& options,
                                                         const OctomapOptions& octomap_options = {});

}  // namespace torrt
