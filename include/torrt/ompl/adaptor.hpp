#pragma once
// OMPL adaptor: plan with any OMPL geometric planner on a torrt map.
//
// Two set-ups of the same ompl::base::RealVectorStateSpace(3), bounded by the C-space box:
//   * certified (setupCertified): a StateValidityChecker and a MotionValidator backed by a torrt
//     CollisionChecker. A motion is valid only if checkSegment() certifies clearance >= S along
//     the whole segment (docs/collision.md), so every OMPL path is as safe as a torrt path.
//   * "as OMPL users usually do" (setupAsUsersDo): a validity checker that asks the map's kd-tree
//     for the nearest point and accepts a state when it is at least S away (the plain point rule:
//     no airborne columns), with OMPL's DiscreteMotionValidator checking states every
//     `resolution` x (largest extent of the space) along a motion (OMPL's default is 0.01).
//     Nothing between two checked states is guaranteed: that is what the benchmark measures.
// Both count their checks (relaxed atomics; the classes are as thread-safe as OMPL requires).
//
// This library (torrt_ompl) is the only part of torrt whose public header includes OMPL.
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

namespace torrt::omplx {

/// Check counters shared by a validity checker and its motion validator.
struct CheckCounts {
  std::atomic<std::uint64_t> state_checks{0};      ///< StateValidityChecker::isValid calls
  std::atomic<std::uint64_t> motion_checks{0};     ///< MotionValidator::checkMotion calls
  std::atomic<std::uint64_t> distance_queries{0};  ///< kd-tree / clearance evaluations made for them
  void reset() {
    state_checks = 0;
    motion_checks = 0;
    distance_queries = 0;
  }
};
using CheckCountsPtr = std::shared_ptr<CheckCounts>;

/// A 3-D real vector space bounded by `box` (local frame). Throws InvalidArgument if box is empty.
std::shared_ptr<ompl::base::RealVectorStateSpace> makeStateSpace(const Aabb& box);

Vec3 toVec3(const ompl::base::State* state);
void fromVec3(const Vec3& p, ompl::base::State* state);
Path toPath(const ompl::geometric::PathGeometric& path);

/// Valid iff checker.checkPoint(p) is free (in the C-space, clearance >= S). clearance() returns
/// the certified clearance minus S (>= 0 for valid states), as OMPL's "distance to invalidity".
class CertifiedValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  CertifiedValidityChecker(const ompl::base::SpaceInformationPtr& si, CheckerPtr checker, CheckCountsPtr counts);
  bool isValid(const ompl::base::State* state) const override;
  bool isValid(const ompl::base::State* state, double& dist) const override;
  double clearance(const ompl::base::State* state) const override;

 private:
  CheckerPtr checker_;
  CheckCountsPtr counts_;
};

/// checkMotion(a, b) is checker.checkSegment(a, b).free: certified along the whole segment.
/// The lastValid overload is checker.certifiedPrefix(a, b): it reports the end of the certified
/// part (a certified-free prefix, never beyond the first obstacle).
class CertifiedMotionValidator final : public ompl::base::MotionValidator {
 public:
  CertifiedMotionValidator(const ompl::base::SpaceInformationPtr& si, CheckerPtr checker, CheckCountsPtr counts);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  CheckerPtr checker_;
  CheckCountsPtr counts_;
};

/// "As users do": in bounds and map.nearestDistance(p) >= S (one kd-tree query per state).
class NearestPointValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  NearestPointValidityChecker(const ompl::base::SpaceInformationPtr& si, MapPtr map, double safe_distance_m,
                              CheckCountsPtr counts);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;

 private:
  MapPtr map_;
  double safe_distance_m_;
  CheckCountsPtr counts_;
};

/// A SpaceInformation over makeStateSpace(checker->cspace()) with the certified checker and
/// motion validator, set up. `counts` may be null (a fresh one is made; read it from the result).
struct OmplSetup {
  ompl::base::SpaceInformationPtr si;
  CheckCountsPtr counts;
};
OmplSetup setupCertified(CheckerPtr checker, CheckCountsPtr counts = nullptr);

/// The "as users do" SpaceInformation over the box `cspace` (usually the certified checker's):
/// NearestPointValidityChecker + OMPL's DiscreteMotionValidator with
/// setStateValidityCheckingResolution(resolution) (a fraction of the space's largest extent).
OmplSetup setupAsUsersDo(MapPtr map, const Aabb& cspace, double safe_distance_m, double resolution = 0.01,
                         CheckCountsPtr counts = nullptr);

}  // namespace torrt::omplx
