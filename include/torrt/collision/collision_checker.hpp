#pragma once
// The collision interface: the planner and the smoothers ask "is this point / segment free, and
// with how much clearance"; they never see a kd-tree.
//
// The guarantee (docs/collision.md). Let O be the obstacle set: the backend's obstacles (the map
// points, Full3d), or those together with the vertical column below each map point (Airborne:
// the space under a sampled roof or ground is solid), together with the forbidden set of the
// options' zones (zones.hpp: inside an exclusion prism, outside the inclusion prisms). Then
//   * clearance(p) <= dist(p, O)                 -- a certified lower bound, never an overestimate;
//   * dist(., O) is 1-Lipschitz, so every x with |x - p| <= clearance(p) - S is also >= S from O;
//   * checkSegment(a, b).free implies every point of [a, b] is in the C-space and >= S from O;
//   * certifiedPrefix(a, b) implies the same for [a, last_valid].
// All queries are const and thread-safe; counters are atomic.
//
// The obstacle model is a DistanceBackend (distance_backend.hpp): the factories below build the
// map-based ones, and a user can supply their own.
#include "torrt/collision/distance_backend.hpp"
#include "torrt/collision/zones.hpp"
#include "torrt/core/types.hpp"
#include "torrt/map/point_cloud_map.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace torrt {

enum class PointStatus {
  Free,          ///< in the C-space and clearance >= S
  OutOfRange,    ///< outside the C-space box (Algorithm 4, OUTOFRANGE)
  TooClose,      ///< clearance < S (Algorithm 4, CHECKPOINT HIT)
  BelowSurface,  ///< airborne maps: under a sampled surface (inside a building, under ground)
  Uncertified,   ///< segments only: clearance barely above S, too thin a margin to certify
};
std::string toString(PointStatus s);

struct PointCheck {
  PointStatus status = PointStatus::Free;
  double clearance_m = 0.0;  ///< certified lower bound on the distance to the obstacle set
  bool free() const { return status == PointStatus::Free; }
};

struct SegmentCheck {
  bool free = false;
  PointStatus reason = PointStatus::Free;  ///< why it is not free
  Vec3 blocked_at{Vec3::Zero()};           ///< first query point found blocked (when !free)
  double min_clearance_m = 0.0;            ///< smallest clearance among the query points made
  double end_clearance_m = 0.0;            ///< clearance at b (when the check got that far)
  std::uint64_t queries = 0;               ///< clearance queries this check made
};

struct QueryCounters {
  std::uint64_t point_checks = 0;
  std::uint64_t segment_checks = 0;
  std::uint64_t clearance_queries = 0;  ///< every clearance evaluation, including those inside segments
};

struct CheckerOptions {
  double safe_distance_m = 3.0;  ///< S (paper eq. 1)
  MapKind map_kind = MapKind::Airborne;
  Aabb cspace;                      ///< the C-space box, local frame; empty = the map bounds
  double min_advance_ratio = 0.01;  ///< segment stepping gives up (Uncertified) when a step < ratio * S
  double height_cell_m = 0.0;       ///< airborne surface grid cell; 0 = auto (S / 8, >= 0.05 m)
  std::vector<PrismZone> zones;     ///< keep-out / keep-in prisms, local frame (zones.hpp); none by default
  void validate() const;            ///< throws InvalidArgument naming the bad field
};

/// Where a march from a toward b stopped (certifiedPrefix).
struct PrefixCheck {
  bool free = false;                       ///< the whole of [a, b] is certified
  PointStatus reason = PointStatus::Free;  ///< why the march stopped (when !free)
  double fraction = 0.0;                   ///< [a, a + fraction (b - a)] is certified free (0 if a is not)
  Vec3 last_valid{Vec3::Zero()};           ///< a + fraction (b - a)
  std::uint64_t queries = 0;               ///< clearance queries this check made
};

/// The certified collision checker over one obstacle model (a DistanceBackend). It owns the
/// options, the C-space box, the airborne column rule and the fast rejections built from the map,
/// and the counters. A checker is a cheap handle: copies and inflated() views share the backend,
/// the map structures and the counters.
class CollisionChecker {
 public:
  /// `map` gives the default C-space (its bounds) and, on airborne maps, the surface columns; it
  /// may be null for a backend that needs neither (then options.cspace must be set and the map
  /// kind Full3d). Throws InvalidArgument for a null backend, bad options or a missing map.
  CollisionChecker(std::shared_ptr<const DistanceBackend> backend, const CheckerOptions& options, MapPtr map = nullptr);

  double safeDistance() const { return safe_m_; }
  /// The shortest step a segment march certifies [m] (min_advance_ratio x S). A point whose
  /// clearance is below S + minAdvance() is free, but no certified segment can leave it in most
  /// directions: planners refuse such endpoints (describeEndpointProblem).
  double minAdvance() const { return min_advance_m_; }
  const Aabb& cspace() const;
  MapKind mapKind() const;
  /// The options' keep-out / keep-in zones (local frame), obstacles like the map.
  const std::vector<PrismZone>& zones() const;
  const DistanceBackend& backend() const;
  /// The backend's own storage [bytes].
  std::size_t memoryBytes() const;

  /// Certified lower bound on the distance from p to the obstacle set [m]. May be capped at a
  /// large value (still a valid lower bound), and may answer 0 for a point surely closer than the
  /// checker's S. Counts one clearance query.
  double clearance(const Vec3& p) const;
  /// Like clearance(), without fast rejections that answer 0 for points surely closer than S:
  /// the tightest lower bound the backend has (for reports and error messages).
  double clearanceExact(const Vec3& p) const;
  /// True if p lies under the sampled surface (airborne maps; always false for Full3d).
  bool belowSurface(const Vec3& p) const;
  /// A cheap test (a lookup, no search, not counted as a query) that is true only where p is
  /// certainly closer than S to the obstacle set; false says nothing. For samplers.
  bool surelyBlocked(const Vec3& p) const;

  /// OUTOFRANGE, then CHECKPOINT with the safe distance (Algorithm 4).
  PointCheck checkPoint(const Vec3& p) const;
  bool isFree(const Vec3& p) const { return checkPoint(p).free(); }

  /// Certified segment check: steps along [a, b] by clearance - S (each free query point
  /// certifies a ball), so clearance >= S holds on the whole segment when it returns free.
  SegmentCheck checkSegment(const Vec3& a, const Vec3& b) const;
  /// The same, with a known clearance at a (e.g. stored with a tree node) to save a query.
  /// It must be clearance(a) itself (so that the answer is the one a fresh check gives); a
  /// negative value means unknown.
  SegmentCheck checkSegment(const Vec3& a, double clearance_a, const Vec3& b) const;
  /// The same, with known clearances at both ends (each clearance() itself, or negative).
  SegmentCheck checkSegment(const Vec3& a, double clearance_a, const Vec3& b, double clearance_b) const;
  /// The certified-free prefix of [a, b]: marches from a by certified balls (radius clearance -
  /// S) and stops at the first query closer than S, or at a step below the minimum advance.
  PrefixCheck certifiedPrefix(const Vec3& a, const Vec3& b) const;

  /// The same obstacles with the safe distance S + margin_m (and the minimum advance
  /// min_advance_ratio * (S + margin_m)): certifies with room to spare. The clearance values are
  /// this checker's. Throws InvalidArgument unless S + margin_m > 0.
  CollisionChecker inflated(double margin_m) const;

  QueryCounters counters() const;
  void resetCounters() const;

 private:
  struct Shared;
  CollisionChecker(std::shared_ptr<Shared> shared, double safe_m, double min_advance_m);
  /// The status of a query point with clearance c (Uncertified when c >= S).
  PointStatus blockedStatus(const Vec3& p, double c) const;

  std::shared_ptr<Shared> shared_;
  double safe_m_ = 0.0;
  double min_advance_m_ = 0.0;
};

using CheckerPtr = std::shared_ptr<const CollisionChecker>;

/// The PCL kd-tree backend on the raw cloud (the map's own kd-tree). Throws InvalidArgument for
/// a null map or bad options.
CheckerPtr makeKdTreeChecker(MapPtr map, const CheckerOptions& options);

/// Re-verifies a path from scratch, edge by edge in path order, with plain checkSegment() calls
/// (the test every path torrt writes must pass). Returns the index of the first edge that is not
/// certified free, or -1 if the whole path is. An empty path fails at 0; a single point is
/// certified when checkPoint() calls it free.
long firstUncertifiedEdge(const CollisionChecker& checker, const Path& path);

/// Path clearance: the minimum of clearance() along the polyline, sampled every `spacing_m` and
/// at every vertex (for reports; certification uses checkSegment).
double pathMinClearance(const CollisionChecker& checker, const Path& path, double spacing_m = 0.1);

}  // namespace torrt
