// The certified checker against the brute-force oracle (test/support/oracle.hpp): clearance is
// a lower bound and close to exact; every free segment is >= S everywhere; below-surface rule.
#include "support/data.hpp"
#include "support/oracle.hpp"
#include "torrt/collision/collision_checker.hpp"
#include "torrt/core/error.hpp"
#include "torrt/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace torrt;

namespace {

MapPtr randomCloud(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<Vec3f> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(float(rng.uniform(0, 50)), float(rng.uniform(0, 50)), float(rng.uniform(0, 20)));
  return PointCloudMap::fromPoints(pts, CleaningOptions{}, "random");
}

/// A box building (roof + ground only, no walls: as an airborne scan sees it).
MapPtr roofAndGround() {
  std::vector<Vec3f> pts;
  for (float x = 0; x <= 60; x += 0.5f)
    for (float y = 0; y <= 60; y += 0.5f) {
      const bool roof = x >= 20 && x <= 40 && y >= 20 && y <= 40;
      pts.emplace_back(x, y, roof ? 25.0f : 0.0f);
    }
  return PointCloudMap::fromPoints(pts, CleaningOptions{}, "roof");
}

void checkAgainstOracle(const MapPtr& map, MapKind kind, double s, std::uint64_t seed, int n_points, int n_segments,
                        double max_gap) {
  CheckerOptions o;
  o.safe_distance_m = s;
  o.map_kind = kind;
  auto cc = makeKdTreeChecker(map, o);
  const Aabb& b = cc->cspace();
  Rng rng(seed);
  auto sample = [&] { return uniformIn(rng, b); };
  int surely = 0, blocked_points = 0;
  for (int i = 0; i < n_points; ++i) {
    const Vec3 p = sample();
    const double c = cc->clearance(p);
    const double ce = cc->clearanceExact(p);
    const double exact = test::bruteClearance(map->points(), kind, p);
    ASSERT_LE(c, exact + 1e-9) << "clearance must never overestimate, at " << formatVec(p);
    ASSERT_LE(ce, exact + 1e-9) << "clearanceExact must never overestimate, at " << formatVec(p);
    ASSERT_GE(ce, exact - max_gap) << "clearanceExact too conservative at " << formatVec(p);
    if (kind == MapKind::Full3d) {
      // The fast rejection answers 0 only where the point is surely closer than S.
      if (c != ce) {
        ASSERT_EQ(c, 0.0);
        ASSERT_LT(exact, s);
      }
    } else if (c == 0.0) {
      // Airborne: 0 = "closer than S" from the occupancy grid or the surface pyramid's early out,
      // which may be wrong only by the bound's own slack.
      ASSERT_LT(exact, s + max_gap) << "rejected a point well clear of the map at " << formatVec(p);
    } else {
      ASSERT_GE(c, exact - max_gap) << "clearance too conservative at " << formatVec(p);
    }
    EXPECT_EQ(cc->checkPoint(p).free(), c >= s);
    if (cc->surelyBlocked(p)) {
      ++surely;
      ASSERT_LT(exact, s) << "surelyBlocked at a free point " << formatVec(p);
    }
    if (exact < s) ++blocked_points;
  }
  if (kind == MapKind::Airborne && blocked_points >= 20) {
    // The sampler's lookup must catch a good share of the blocked points to be worth having.
    EXPECT_GT(surely, blocked_points / 4) << surely << " of " << blocked_points;
  }
  int free_count = 0, blocked_count = 0;
  for (int i = 0; i < n_segments; ++i) {
    const Vec3 a = sample();
    const Vec3 dir = uniformVec(rng, Vec3(-1, -1, -0.3), Vec3(1, 1, 0.3)).normalized();
    const Vec3 d = dir * rng.uniform(1, 15);
    Vec3 e = a + d;
    if (!b.contains(e)) continue;
    const SegmentCheck sc = cc->checkSegment(a, e);
    // The same queries whichever way round, and with a's clearance passed in.
    const SegmentCheck rev = cc->checkSegment(e, a);
    ASSERT_EQ(rev.free, sc.free) << formatVec(a) << " -> " << formatVec(e);
    if (sc.free) {
      ASSERT_EQ(rev.queries, sc.queries);
    }
    ASSERT_EQ(cc->checkSegment(a, cc->clearance(a), e).free, sc.free);
    const SegmentCheck known = cc->checkSegment(a, cc->clearance(a), e, cc->clearance(e));
    ASSERT_EQ(known.free, sc.free);
    if (sc.free) {
      ASSERT_EQ(known.queries + 2, sc.queries);  // the two end queries saved
    }
    // The exact brute-force minimum along the segment, bracketed: lower is certified (not a
    // sampled minimum, which overstates it by up to half the spacing), upper is a real point.
    const test::ClearanceBracket bracket = test::bruteClearanceBracket(map->points(), kind, {a, e}, s, 1e-6, s + 1.0);
    const double truth = bracket.upper;
    if (sc.free) {
      ++free_count;
      // Certification says every point is >= S: the certified lower bound shows it to 1e-6.
      ASSERT_GE(bracket.lower, s - 1e-6) << "certified segment comes too close: " << formatVec(a) << " -> "
                                         << formatVec(e);
    } else {
      ++blocked_count;
      if (sc.reason == PointStatus::TooClose || sc.reason == PointStatus::BelowSurface) {
        // The blocked point's exact clearance is below S plus the checker's conservatism.
        ASSERT_LT(test::bruteClearance(map->points(), kind, sc.blocked_at), s + max_gap);
      }
      if (truth < s) {
        EXPECT_NE(sc.reason, PointStatus::Free);
      }
    }
  }
  EXPECT_GT(free_count, 0);
  EXPECT_GT(blocked_count, 0);
}

}  // namespace

TEST(Collision, Full3dMatchesOracleExactly) {
  checkAgainstOracle(randomCloud(1, 3000), MapKind::Full3d, 1.5, 11, 400, 300, 1e-4);
}

TEST(Collision, AirborneIsACertifiedLowerBound) {
  // The surface grid cell is S/8: the bound is at most a cell diagonal below the exact value.
  checkAgainstOracle(randomCloud(2, 150), MapKind::Airborne, 1.0, 12, 400, 300, 1.0 / 8 * std::sqrt(2.0) + 1e-4);
}

TEST(Collision, AirborneBoundHoldsOnSmallAndOddGrids) {
  // Surface grids of 1 to ~60 cells a side, none a multiple of the pyramid's 4 x 4 leaf blocks:
  // the padding and the shallow pyramids must give the same certified bound as a large map.
  const double s = 1.5, cell = s / 8, max_gap = cell * std::sqrt(2.0) + 1e-6;
  std::uint64_t seed = 100;
  for (const double wx : {0.0, 0.3, 1.1, 2.9, 7.3, 11.0})
    for (const double wy : {0.0, 0.7, 5.2}) {
      Rng rng(++seed);
      std::vector<Vec3f> pts;
      for (int i = 0; i < 60; ++i)
        pts.emplace_back(float(rng.uniform(0, wx)), float(rng.uniform(0, wy)), float(rng.uniform(0, 4)));
      auto map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "small");
      CheckerOptions o;
      o.safe_distance_m = s;
      o.cspace = Aabb(Vec3(-6, -6, -1), Vec3(wx + 6, wy + 6, 10));
      auto cc = makeKdTreeChecker(map, o);
      for (int k = 0; k < 300; ++k) {
        const Vec3 p = uniformIn(rng, o.cspace);
        const double c = cc->clearance(p);
        const double exact = test::bruteClearance(map->points(), MapKind::Airborne, p);
        ASSERT_LE(c, exact + 1e-9) << wx << " x " << wy << " at " << formatVec(p);
        if (c == 0.0)
          ASSERT_LT(exact, s + max_gap) << wx << " x " << wy << " at " << formatVec(p);
        else
          ASSERT_GE(c, exact - max_gap) << wx << " x " << wy << " at " << formatVec(p);
      }
    }
}

TEST(Collision, UnderARoofIsSolidOnAirborneMaps) {
  auto map = roofAndGround();
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.map_kind = MapKind::Airborne;
  auto cc = makeKdTreeChecker(map, o);
  // Inside the building, 12 m from roof and ground: a pure nearest-neighbour check calls it free.
  const Vec3 inside(30, 30, 12);
  EXPECT_GT(map->nearestDistance(inside), 10.0);
  const PointCheck pc = cc->checkPoint(inside);
  EXPECT_EQ(pc.status, PointStatus::BelowSurface);
  // Beside the unsampled wall: 2 m from the wall plane, far from every point.
  EXPECT_FALSE(cc->isFree(Vec3(18, 30, 12)));
  EXPECT_TRUE(cc->isFree(Vec3(10, 30, 12)));
  // A segment through the building is rejected although both ends are free.
  const SegmentCheck sc = cc->checkSegment(Vec3(10, 30, 12), Vec3(50, 30, 12));
  EXPECT_FALSE(sc.free);
  // The same map as full3d lets it through: only points count there.
  o.map_kind = MapKind::Full3d;
  EXPECT_TRUE(makeKdTreeChecker(map, o)->checkSegment(Vec3(10, 30, 12), Vec3(50, 30, 12)).free);
}

TEST(Collision, OutOfRangeAndCounters) {
  auto map = roofAndGround();
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.cspace = Aabb(Vec3(0, 0, 0), Vec3(60, 60, 40));
  auto cc = makeKdTreeChecker(map, o);
  EXPECT_EQ(cc->checkPoint(Vec3(30, 30, 45)).status, PointStatus::OutOfRange);
  EXPECT_EQ(cc->checkPoint(Vec3(std::nan(""), 1, 1)).status, PointStatus::OutOfRange);
  EXPECT_EQ(cc->checkSegment(Vec3(5, 5, 30), Vec3(5, 5, 41)).reason, PointStatus::OutOfRange);
  cc->resetCounters();
  const SegmentCheck sc = cc->checkSegment(Vec3(5, 5, 30), Vec3(55, 5, 30));
  EXPECT_TRUE(sc.free);
  EXPECT_GE(sc.queries, 2u);
  EXPECT_EQ(cc->counters().segment_checks, 1u);
  EXPECT_EQ(cc->counters().clearance_queries, sc.queries);
}

TEST(Collision, StepsByClearanceNotFixedSpacing) {
  // In open sky a long segment is certified by a handful of balls.
  auto map = roofAndGround();
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.cspace = Aabb(Vec3(0, 0, 0), Vec3(60, 60, 200));
  auto cc = makeKdTreeChecker(map, o);
  const SegmentCheck sc = cc->checkSegment(Vec3(0, 0, 150), Vec3(60, 60, 150));
  EXPECT_TRUE(sc.free);
  EXPECT_LE(sc.queries, 4u);
}

TEST(Collision, GrazingSegmentEndsBlockedNotUncertified) {
  // A segment passing 1.5 m from a pole (S = 3). Marching from the ends by c - S would crawl
  // toward the points where the clearance reaches S and give up there as Uncertified after many
  // shrinking steps; querying the middle of the uncertified gap finds the blocked stretch.
  std::vector<Vec3f> pts;
  for (float z = 0; z <= 40; z += 0.25f) pts.emplace_back(30.0f, 30.0f, z);
  auto map = PointCloudMap::fromPoints(pts, CleaningOptions{}, "pole");
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  o.map_kind = MapKind::Full3d;
  o.cspace = Aabb(Vec3(0, 0, 0), Vec3(60, 60, 40));
  auto cc = makeKdTreeChecker(map, o);
  const SegmentCheck sc = cc->checkSegment(Vec3(0, 31.5, 20), Vec3(60, 31.5, 20));
  EXPECT_FALSE(sc.free);
  EXPECT_EQ(sc.reason, PointStatus::TooClose) << toString(sc.reason);
  EXPECT_LT(test::bruteClearance(map->points(), MapKind::Full3d, sc.blocked_at), 3.0);
  EXPECT_LE(sc.queries, 4u);
  // Passing at 3.5 m the same segment is free.
  EXPECT_TRUE(cc->checkSegment(Vec3(0, 33.5, 20), Vec3(60, 33.5, 20)).free);
}

TEST(Collision, BadOptionsNameTheField) {
  CheckerOptions o;
  o.safe_distance_m = -1;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("safe_distance_m"), std::string::npos);
  }
}

TEST(Collision, RealMapsAgainstOracle) {
  TORRT_REQUIRE_REAL_MAPS();
  for (const char* f : {"TO_core_last_zoom.ply", "ahn3_delft_merged.ply"}) {
    auto map = test::realMap(f);
    ASSERT_TRUE(map);
    checkAgainstOracle(map, MapKind::Airborne, 3.0, 5, 60, 40, 3.0 / 8 * std::sqrt(2.0) + 1e-4);
  }
}

TEST(Collision, TorontoTowersAreSolid) {
  TORRT_REQUIRE_DATA_FILE("TO_core_last_zoom.ply");
  // The maps README: 79 % of random points > 3 m below the top surface are > 3 m from every
  // point. Under the airborne rule none of them may be free.
  auto map = test::realMap("TO_core_last_zoom.ply");
  ASSERT_NE(map, nullptr) << "TO_core_last_zoom.ply did not load";
  CheckerOptions o;
  o.safe_distance_m = 3.0;
  auto cc = makeKdTreeChecker(map, o);
  Rng rng(9);
  int tested = 0;
  const Aabb& b = map->bounds();
  while (tested < 300) {
    const Vec3 p = uniformIn(rng, b);
    // top surface above p: highest point within 1 m horizontally
    double top = -1e9;
    for (const auto& q : map->points())
      if (std::hypot(q.x() - p.x(), q.y() - p.y()) < 1.0) top = std::max(top, double(q.z()));
    if (top < p.z() + 3.0) continue;
    ++tested;
    ASSERT_FALSE(cc->isFree(p)) << formatVec(p) << " is " << top - p.z() << " m under the surface";
  }
}

TEST(Oracle, BracketIsCertifiedBetweenSamples) {
  // A point 0.5 m beside a segment, midway between two of the oracle's 0.1 m samples: a sampled
  // minimum says ~0.5025, the bracket holds 0.5 within its tolerance, under both rules.
  const std::vector<Vec3f> pts = {Vec3f(0.05f, 0.5f, 10.0f)};
  const Path seg = {Vec3(0, 0, 10), Vec3(1, 0, 10)};
  for (const MapKind kind : {MapKind::Full3d, MapKind::Airborne}) {
    const test::ClearanceBracket b = test::bruteClearanceBracket(pts, kind, seg, 1e9, 1e-6, 5.0);
    EXPECT_LE(b.lower, 0.5);
    EXPECT_GE(b.upper, 0.5 - 1e-7);  // float point
    EXPECT_LE(b.upper - b.lower, 1e-6);
    EXPECT_GT(test::bruteMinClearance(pts, kind, seg, 0.1), 0.5 + 1e-3);  // what sampling alone says
  }
  // With a floor, only what lies below it is refined: a path clear of the floor is still bounded.
  const test::ClearanceBracket f = test::bruteClearanceBracket(pts, MapKind::Full3d, seg, 0.25, 1e-6, 5.0);
  EXPECT_GE(f.lower, 0.25 - 1e-6);
  EXPECT_LE(f.lower, 0.5);
}

TEST(PathMinClearance, IsTheCheckersClearanceAtTheBruteForceSamples) {
  // pathMinClearance samples clearance() every spacing_m and at every vertex: the samples are
  // bruteMinClearance's, so it is never above that minimum (clearance() is a certified lower
  // bound) and, where every sample keeps S, within the checker's own slack of it.
  for (const MapKind kind : {MapKind::Full3d, MapKind::Airborne}) {
    const double s = 1.5;
    const double gap = kind == MapKind::Full3d ? 1e-4 : s / 8 * std::sqrt(2.0) + 1e-4;
    const MapPtr map = randomCloud(kind == MapKind::Full3d ? 21 : 22, kind == MapKind::Full3d ? 400 : 120);
    CheckerOptions o;
    o.safe_distance_m = s;
    o.map_kind = kind;
    o.cspace = Aabb(Vec3(0, 0, 0), Vec3(50, 50, 30));
    const CheckerPtr cc = makeKdTreeChecker(map, o);
    Rng rng(kind == MapKind::Full3d ? 5 : 6);
    int clear = 0, close = 0;
    for (int i = 0; i < 60; ++i) {
      Path path;
      for (int k = 0; k < 4; ++k) path.push_back(uniformVec(rng, Vec3(2, 2, 2), Vec3(48, 48, 28)));
      const double spacing = i % 2 ? 0.1 : 0.37;
      const double pm = pathMinClearance(*cc, path, spacing);
      const double brute = test::bruteMinClearance(map->points(), kind, path, spacing);
      ASSERT_LE(pm, brute + 1e-9) << "above the truth at its own samples, path " << i;
      if (brute >= s + gap) {
        ++clear;
        ASSERT_GE(pm, brute - gap) << "path " << i;
      } else {
        ++close;
        ASSERT_LT(pm, s + gap) << "path " << i;
      }
    }
    EXPECT_GT(clear, 0) << toString(kind);
    EXPECT_GT(close, 0) << toString(kind);
  }
  // A single vertex is its point's clearance.
  const MapPtr one =
      PointCloudMap::fromPoints(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(40, 40, 0)}, CleaningOptions{}, "two");
  CheckerOptions o;
  o.safe_distance_m = 1.0;
  o.map_kind = MapKind::Full3d;
  o.cspace = Aabb(Vec3(-10, -10, -10), Vec3(50, 50, 10));
  const CheckerPtr cc = makeKdTreeChecker(one, o);
  EXPECT_NEAR(pathMinClearance(*cc, Path{Vec3(3, 4, 0)}), 5.0, 1e-4);
  // A segment passing 2 m beside the point, midway between two 1 m samples: the sampled value,
  // not the segment's (this is a sampled report, as documented).
  EXPECT_NEAR(pathMinClearance(*cc, Path{Vec3(-0.5, 2, 0), Vec3(0.5, 2, 0)}, 1.0), std::hypot(0.5, 2.0), 1e-4);
}
