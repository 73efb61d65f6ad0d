// OMPL adaptor: certified validity/motion checking backed by a torrt CollisionChecker, and the
// usual nearest-point + discrete-motion set-up for comparison (include/torrt/ompl/adaptor.hpp).
#include "torrt/ompl/adaptor.hpp"

#include "torrt/core/error.hpp"

#include <ompl/base/DiscreteMotionValidator.h>

#include <cmath>

namespace ob = ompl::base;

namespace torrt::omplx {

std::shared_ptr<ob::RealVectorStateSpace> makeStateSpace(const Aabb& box) {
  if (box.empty() || !box.min_m.allFinite() || !box.max_m.allFinite())
    throw InvalidArgument("cspace: an OMPL state space needs a finite, non-empty box");
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (unsigned i = 0; i < 3; ++i) {
    bounds.setLow(i, box.min_m[static_cast<int>(i)]);
    bounds.setHigh(i, box.max_m[static_cast<int>(i)]);
  }
  space->setBounds(bounds);
  return space;
}

Vec3 toVec3(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return {s->values[0], s->values[1], s->values[2]};
}

void fromVec3(const Vec3& p, ob::State* state) {
  auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < 3; ++i) s->values[i] = p[i];
}

Path toPath(const ompl::geometric::PathGeometric& path) {
  Path out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(toVec3(path.getState(i)));
  return out;
}

// ---------------------------------------------------------------- certified

CertifiedValidityChecker::CertifiedValidityChecker(const ob::SpaceInformationPtr& si, CheckerPtr checker,
                                                   CheckCountsPtr counts)
    : ob::StateValidityChecker(si), checker_(std::move(checker)), counts_(std::move(counts)) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::BOUNDED_APPROXIMATE;
}

bool CertifiedValidityChecker::isValid(const ob::State* state) const {
  counts_->state_checks.fetch_add(1, std::memory_order_relaxed);
  counts_->distance_queries.fetch_add(1, std::memory_order_relaxed);
  return checker_->checkPoint(toVec3(state)).free();
}

bool CertifiedValidityChecker::isValid(const ob::State* state, double& dist) const {
  counts_->state_checks.fetch_add(1, std::memory_order_relaxed);
  counts_->distance_queries.fetch_add(1, std::memory_order_relaxed);
  const PointCheck pc = checker_->checkPoint(toVec3(state));
  dist = pc.clearance_m - checker_->safeDistance();
  return pc.free();
}

double CertifiedValidityChecker::clearance(const ob::State* state) const {
  counts_->distance_queries.fetch_add(1, std::memory_order_relaxed);
  return checker_->clearance(toVec3(state)) - checker_->safeDistance();
}

CertifiedMotionValidator::CertifiedMotionValidator(const ob::SpaceInformationPtr& si, CheckerPtr checker,
                                                   CheckCountsPtr counts)
    : ob::MotionValidator(si), checker_(std::move(checker)), counts_(std::move(counts)) {}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  counts_->motion_checks.fetch_add(1, std::memory_order_relaxed);
  const SegmentCheck sc = checker_->checkSegment(toVec3(s1), toVec3(s2));
  counts_->distance_queries.fetch_add(sc.queries, std::memory_order_relaxed);
  if (sc.free)
    ++valid_;
  else
    ++invalid_;
  return sc.free;
}

bool CertifiedMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  counts_->motion_checks.fetch_add(1, std::memory_order_relaxed);
  const PrefixCheck pc = checker_->certifiedPrefix(toVec3(s1), toVec3(s2));
  counts_->distance_queries.fetch_add(pc.queries, std::memory_order_relaxed);
  if (pc.free) {
    ++valid_;
    return true;
  }
  ++invalid_;
  // The fraction is 0 when s1 itself is not certified: OMPL then gets s1 back.
  last_valid.second = pc.fraction;
  if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, pc.fraction, last_valid.first);
  return false;
}

// ---------------------------------------------------------------- as users do

NearestPointValidityChecker::NearestPointValidityChecker(const ob::SpaceInformationPtr& si, MapPtr map,
                                                         double safe_distance_m, CheckCountsPtr counts)
    : ob::StateValidityChecker(si),
      map_(std::move(map)),
      safe_distance_m_(safe_distance_m),
      counts_(std::move(counts)) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool NearestPointValidityChecker::isValid(const ob::State* state) const {
  counts_->state_checks.fetch_add(1, std::memory_order_relaxed);
  if (!si_->satisfiesBounds(state)) return false;
  counts_->distance_queries.fetch_add(1, std::memory_order_relaxed);
  return map_->nearestDistance(toVec3(state)) >= safe_distance_m_;
}

double NearestPointValidityChecker::clearance(const ob::State* state) const {
  counts_->distance_queries.fetch_add(1, std::memory_order_relaxed);
  return map_->nearestDistance(toVec3(state)) - safe_distance_m_;
}

// ---------------------------------------------------------------- set-ups

OmplSetup setupCertified(CheckerPtr checker, CheckCountsPtr counts) {
  if (!checker) throw InvalidArgument("checker: null");
  if (!counts) counts = std::make_shared<CheckCounts>();
  auto si = std::make_shared<ob::SpaceInformation>(makeStateSpace(checker->cspace()));
  si->setStateValidityChecker(std::make_shared<CertifiedValidityChecker>(si, checker, counts));
  si->setMotionValidator(std::make_shared<CertifiedMotionValidator>(si, checker, counts));
  si->setup();
  return {si, counts};
}

OmplSetup setupAsUsersDo(MapPtr map, const Aabb& cspace, double safe_distance_m, double resolution,
                         CheckCountsPtr counts) {
  if (!map) throw InvalidArgument("map: null");
  if (!(safe_distance_m > 0) || !std::isfinite(safe_distance_m))
    throw InvalidArgument("safe_distance_m: " + std::to_string(safe_distance_m) + " must be > 0");
  if (!(resolution > 0 && resolution <= 1))
    throw InvalidArgument("resolution: " + std::to_string(resolution) + " must be in (0, 1]");
  if (!counts) counts = std::make_shared<CheckCounts>();
  auto si = std::make_shared<ob::SpaceInformation>(makeStateSpace(cspace));
  si->setStateValidityChecker(
      std::make_shared<NearestPointValidityChecker>(si, std::move(map), safe_distance_m, counts));
  si->setStateValidityCheckingResolution(resolution);
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  si->setup();
  return {si, counts};
}

}  // namespace torrt::omplx
