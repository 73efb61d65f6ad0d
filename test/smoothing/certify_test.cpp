// The curve certificate is sound: whatever it certifies is >= S from the obstacles at every
// sampled instant (exact analytic oracle), and what it rejects is really close where it says.
#include "sphere_world.hpp"

#include "torrt/core/rng.hpp"
#include "torrt/smoothing/certify.hpp"
#include "torrt/smoothing/min_snap.hpp"

#include <gtest/gtest.h>

namespace torrt {
namespace {

using test::Ball;
using test::SphereWorldChecker;

TEST(Certify, SoundOnRandomCurvesAmongBalls) {
  Rng rng(2024);
  std::vector<Ball> balls;
  for (int i = 0; i < 25; ++i) {
    const Vec3 centre = uniformIn(rng, Aabb(Vec3(0, 0, 0), Vec3(60, 60, 20)));
    balls.push_back({centre, rng.uniform(1.0, 4.0)});
  }
  const SphereWorldChecker world(balls, 1.5, Aabb(Vec3(-5, -5, -5), Vec3(65, 65, 25)));
  int certified = 0, rejected = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Path w;
    for (int k = 0; k < 4; ++k) w.push_back(uniformIn(rng, Aabb(Vec3(0, 0, 0), Vec3(60, 60, 20))));
    const Trajectory traj = minSnapFixedTime(w, {3.0, 4.0, 3.0});
    const CurveCertificate c = certifyTrajectory(traj, world);
    double truth = 1e9;
    bool inside = true;
    for (const auto& s : traj.sample(0.001)) {
      truth = std::min(truth, world.exactDistance(s.p_w_m));
      inside = inside && world.cspace().contains(s.p_w_m);
    }
    if (c.certified) {
      ++certified;
      EXPECT_GE(truth, world.safeDistance() - 1e-9) << "trial " << trial;
      EXPECT_TRUE(inside) << "trial " << trial;
      EXPECT_GE(c.min_clearance_m, truth - 1e-9);  // query points are on the curve
    } else {
      ++rejected;
      if (c.reason == PointStatus::TooClose) {
        EXPECT_LT(world.exactDistance(c.blocked_at), world.safeDistance());
      }
      EXPECT_LT((traj.evaluate(c.t_blocked_s) - c.blocked_at).norm(), 1e-9);
      EXPECT_EQ(c.piece, traj.pieceIndex(c.t_blocked_s));
    }
  }
  // The sweep must exercise both outcomes.
  EXPECT_GT(certified, 3);
  EXPECT_GT(rejected, 3);
}

TEST(Certify, CurveLeavingTheCspaceIsRejected) {
  // p(tau) = (1 + 8 tau, 5, 9 + 6 tau (1 - tau)): both ends inside the box, the apex z = 10.5 above it.
  PolyPiece arc;
  arc.duration_s = 1.0;
  arc.coeffs.resize(3, 3);
  arc.coeffs << 1, 8, 0,  //
      5, 0, 0,            //
      9, 6, -6;
  const Trajectory traj({arc});
  const SphereWorldChecker world({}, 1.0, Aabb(Vec3(0, 0, 0), Vec3(10, 10, 10)));
  const CurveCertificate c = certifyTrajectory(traj, world);
  EXPECT_FALSE(c.certified);
  EXPECT_TRUE(c.reason == PointStatus::OutOfRange || c.reason == PointStatus::Uncertified) << toString(c.reason);
  const SphereWorldChecker big({}, 1.0, Aabb(Vec3(-10, -10, -10), Vec3(20, 20, 20)));
  EXPECT_TRUE(certifyTrajectory(traj, big).certified);
  // An obstacle above the chord but below the apex: the chord would pass, the curve must not.
  const SphereWorldChecker ball({{Vec3(5, 5, 10.6), 0.2}}, 0.5, Aabb(Vec3(-10, -10, -10), Vec3(20, 20, 20)));
  EXPECT_TRUE(ball.checkSegment(Vec3(1, 5, 9), Vec3(9, 5, 9)).free);
  EXPECT_FALSE(certifyTrajectory(traj, ball).certified);
}

}  // namespace
}  // namespace torrt
