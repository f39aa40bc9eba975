#include "hdrive/control/third_order_profile.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>

#include "control_test_support.h"

namespace hdrive {
namespace {

using test::uniform;

struct Move {
  double start, target, T;
  MotionBounds b;
};

Move random_move(std::mt19937_64& rng) {
  const double periods[4] = {0.0, 2.5e-4, 5e-4, 1e-3};
  Move m{uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), periods[rng() % 4],
         MotionBounds{uniform(rng, 0.05, 2.0), uniform(rng, 0.5, 20.0), uniform(rng, 10.0, 1000.0)}};
  return m;
}

TEST(ThirdOrderProfile, HandDerivedDurationsOfTheConstantExperiment) {
  // 0.2 m, v = 0.5, a = 5, j = 100: t1 = (0.2/200)^(1/3) = 0.1 -> v: sqrt(0.005) -> a: 0.05;
  // t2 = sqrt(0.05^2/4 + 0.2/5) - 0.075 = 0.1266 -> v: 0.5/5 - 0.05 = 0.05;
  // t3 = (0.2 - 0.025 - 0.0375 - 0.0125)/0.5 = 0.25.
  const ThirdOrderProfile p(0.2, 0.0, MotionBounds{0.5, 5.0, 100.0});
  EXPECT_NEAR(p.t1(), 0.05, 1e-12);
  EXPECT_NEAR(p.t2(), 0.05, 1e-12);
  EXPECT_NEAR(p.t3(), 0.25, 1e-12);
  EXPECT_NEAR(p.duration(), 0.55, 1e-12);
  EXPECT_NEAR(p.jerk(), -100.0, 1e-9);
  // End of the constant-acceleration phase (t1 + t2 = 0.1): v = j t1^2/2 + a t2 = -(0.125 + 0.25).
  // t1, t2 and the exact-distance jerk each carry a few roundings (< 8 eps relative), the phase sums
  // a few more: 32 eps relative of |v| bounds them all.
  const double v_end_of_accel = -0.375;
  EXPECT_NEAR(p.sample(0.1).velocity, v_end_of_accel, 32 * DBL_EPSILON * std::abs(v_end_of_accel));
  EXPECT_NEAR(p.sample(0.3).velocity, -0.5, 1e-12);  // cruising at -v
}

TEST(ThirdOrderProfile, ReachesTargetExactlyAndRespectsBounds) {
  std::mt19937_64 rng(42);
  for (int n = 0; n < 300; ++n) {
    const Move m = random_move(rng);
    const ThirdOrderProfile p(m.start, m.target, m.b, m.T);
    const double D = p.duration();
    const ProfileSample end = p.sample(D);
    EXPECT_EQ(end.position, m.target);
    EXPECT_EQ(end.velocity, 0.0);
    EXPECT_EQ(end.acceleration, 0.0);
    // Continuity into the hold: the polynomial itself arrives at the target at rest.
    const ProfileSample before = p.sample(D * (1.0 - 1e-12));
    EXPECT_NEAR(before.position, m.target, 1e-9);
    EXPECT_NEAR(before.velocity, 0.0, 1e-9);
    EXPECT_NEAR(before.acceleration, 0.0, 1e-6);
    if (m.T > 0.0) {
      for (double t : {p.t1(), p.t2(), p.t3()}) EXPECT_NEAR(t / m.T, std::round(t / m.T), 1e-6);
      EXPECT_LE(std::abs(p.jerk()), m.b.jerk * (1.0 + 1e-12));
    }
    const int N = 3000;
    for (int k = 0; k <= N; ++k) {
      const ProfileSample s = p.sample(D * k / N);
      ASSERT_LE(std::abs(s.velocity), m.b.velocity * (1.0 + 1e-9)) << "move " << n;
      ASSERT_LE(std::abs(s.acceleration), m.b.acceleration * (1.0 + 1e-9)) << "move " << n;
      ASSERT_LE(std::abs(s.jerk), m.b.jerk * (1.0 + 1e-9)) << "move " << n;
    }
  }
}

TEST(ThirdOrderProfile, PositionIsTheIntegralOfVelocityAndVelocityOfAcceleration) {
  // Simpson's rule on a grid aligned with the seven segments (t1, t2, t1, t3, t1, t2, t1) is exact
  // for the piecewise-cubic position, so the integrals must agree to rounding.
  std::mt19937_64 rng(99);
  for (int n = 0; n < 100; ++n) {
    const Move m = random_move(rng);
    const ThirdOrderProfile p(m.start, m.target, m.b, m.T);
    const double seg[7] = {p.t1(), p.t2(), p.t1(), p.t3(), p.t1(), p.t2(), p.t1()};
    double t0 = 0.0, pos = m.start, vel = 0.0;
    for (double d : seg) {
      const int N = 50;
      const double h = d / N;
      for (int k = 0; k < N; ++k) {
        const double ta = t0 + k * h;
        const ProfileSample a = p.sample(ta), mid = p.sample(ta + 0.5 * h), b = p.sample(ta + h);
        pos += h / 6.0 * (a.velocity + 4.0 * mid.velocity + b.velocity);
        vel += h / 6.0 * (a.acceleration + 4.0 * mid.acceleration + b.acceleration);
        ASSERT_NEAR(pos, b.position, 1e-12) << "move " << n;
        ASSERT_NEAR(vel, b.velocity, 1e-12) << "move " << n;
      }
      t0 += d;
    }
    EXPECT_NEAR(pos, m.target, 1e-12);
    EXPECT_NEAR(vel, 0.0, 1e-12);
  }
}

TEST(ThirdOrderProfile, NegativeMoveMirrorsThePositiveOne) {
  const MotionBounds b{0.4, 3.0, 80.0};
  const ThirdOrderProfile up(0.0, 0.25, b, 5e-4), down(0.0, -0.25, b, 5e-4);
  EXPECT_EQ(up.duration(), down.duration());
  for (double t = 0.0; t < up.duration(); t += 0.01) {
    EXPECT_NEAR(up.sample(t).position, -down.sample(t).position, 1e-15);
    EXPECT_NEAR(up.sample(t).velocity, -down.sample(t).velocity, 1e-15);
  }
}

TEST(ThirdOrderProfile, ZeroLengthMoveIsAtRestWithZeroDuration) {
  const ThirdOrderProfile p(0.1, 0.1, MotionBounds{}, 5e-4);
  EXPECT_EQ(p.duration(), 0.0);
  for (double t : {-1.0, 0.0, 0.5}) {
    const ProfileSample s = p.sample(t);
    EXPECT_EQ(s.position, 0.1);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
}

TEST(ThirdOrderProfile, DiscreteDurationsAreTheContinuousOnesRoundedUp) {
  const MotionBounds b{0.5, 5.0, 100.0};
  const ThirdOrderProfile c(0.0, 0.137, b), d(0.0, 0.137, b, 1e-3);
  EXPECT_NEAR(d.t1(), std::ceil(c.t1() / 1e-3 - 1e-9) * 1e-3, 1e-12);
  EXPECT_NEAR(d.t2(), std::ceil(c.t2() / 1e-3 - 1e-9) * 1e-3, 1e-12);
  EXPECT_NEAR(d.t3(), std::ceil(c.t3() / 1e-3 - 1e-9) * 1e-3, 1e-12);
  // Lowered j meets the distance: p = j t1 (t1 + t2)(2 t1 + t2 + t3).
  EXPECT_NEAR(d.jerk() * d.t1() * (d.t1() + d.t2()) * (2 * d.t1() + d.t2() + d.t3()), 0.137, 1e-12);
}

TEST(ThirdOrderProfile, RejectsInvalidBounds) {
  EXPECT_THROW(ThirdOrderProfile(0.0, 1.0, MotionBounds{0.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(ThirdOrderProfile(0.0, 1.0, MotionBounds{1.0, -1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(ThirdOrderProfile(0.0, 1.0, MotionBounds{1.0, 1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(ThirdOrderProfile(0.0, 1.0, MotionBounds{}, -1e-3), std::invalid_argument);
}

TEST(PointToPointTrajectory, BothOutputsFollowTheirProfilesAfterTheStartTime) {
  const MotionBounds b{0.5, 5.0, 100.0};
  const PointToPointTrajectory tr(Vec2{0.2, -0.1}, Vec2{0.0, 0.1}, b, 5e-4, 0.25);
  EXPECT_NEAR(tr.duration(), 0.25 + std::max(tr.profile_x().duration(), tr.profile_y().duration()), 1e-15);
  EXPECT_EQ(tr.sample(0.1).position, Vec2(0.2, -0.1));
  const TrajectorySample s = tr.sample(0.4);
  EXPECT_EQ(s.position(0), tr.profile_x().sample(0.4 - 0.25).position);
  EXPECT_EQ(s.velocity(1), tr.profile_y().sample(0.4 - 0.25).velocity);
  EXPECT_EQ(tr.sample(tr.duration()).position, Vec2(0.0, 0.1));
}

}  // namespace
}  // namespace hdrive
