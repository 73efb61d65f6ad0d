#pragma once
// An OctoMap backend of the CollisionChecker interface (issue 5, the map-representation
// comparison): the cloud is inserted into an octomap::OcTree at a chosen resolution and the
// clearance is the distance to the nearest occupied leaf centre minus half that leaf's diagonal,
// a certified lower bound of the distance to the points (every point lies inside its leaf).
// Airborne maps add the same below-surface column rule as the kd-tree backend.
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

class OctomapChecker : public CollisionChecker {
 public:
  virtual std::size_t memoryBytes() const = 0;  ///< octomap's own estimate (OcTree::memoryUsage)
  virtual std::size_t leafCount() const = 0;    ///< leaves after pruning
  virtual double resolution() const = 0;
};

/// Builds the octree from the map's points (local frame). Throws InvalidArgument for bad options.
std::shared_ptr<const OctomapChecker> makeOctomapChecker(MapPtr map, const CheckerOptions& options,
                                                         const OctomapOptions& octomap_options = {});

}  // namespace torrt
