// Cogging (cogging.h): a force periodic in each motor's position with the magnet pitch.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrive/twin/cogging.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

const Cogging kCogging{0.024, 4.0, 1.5, 0.3};

TEST(Cogging, PeriodicInThePitchNotInHalfOfIt) {
  for (double p = -0.05; p < 0.05; p += 0.0013) {
    EXPECT_NEAR(kCogging.force(p + kCogging.pitch), kCogging.force(p), 1e-12);
    EXPECT_NEAR(kCogging.force(p + 7.0 * kCogging.pitch), kCogging.force(p), 1e-11);
  }
  // Half a pitch flips the fundamental but not the second harmonic: F(p + tau/2) + F(p) = 2 A2 sin(4 pi p/tau + phi2).
  const double p = 0.005;
  EXPECT_NEAR(kCogging.force(p + 0.5 * kCogging.pitch) + kCogging.force(p),
              2.0 * 1.5 * std::sin(4.0 * std::numbers::pi * p / 0.024 + 0.3), 1e-12);
}

TEST(Cogging, PushesEachAxisAtRestWithTheForceAtItsPosition) {
  // At rest with no current, each axis accelerates with F_cog(position) / mass: X with m_y (3.2),
  // r_x with the two Y motors' forces on 2 m_x. Over one 62.5 us step the force changes by
  // dF/dp * a h^2 / 2 < (2 pi 4/0.024 + 4 pi 1.5/0.024) N/m * 1e-9 m: relative error below 1e-6.
  TwinEffects e;
  e.cogging = kCogging;
  const Rigid3Params p = testing::decoupled_rigid3();
  const double h = 6.25e-5;
  auto plant = testing::make_twin(p, e, h);
  LinkState s;
  s.q << 0.0031, -0.0047, 0.0;  // Y1 = Y2 = 0.5031 m, X = 0.3047 m
  plant.reset(s);
  const MachinePosition at = plant.base().machine_position();
  ASSERT_EQ(plant.step({}, h), PlantStatus::ok);
  const MachinePosition v = plant.base().machine_velocity();
  const double ax = kCogging.force(at.x) / p.m_y;
  const double ay = 2.0 * kCogging.force(at.y1) / (2.0 * p.m_x);
  EXPECT_NEAR(v.x / h, ax, 1e-6 * std::abs(ax));
  EXPECT_NEAR(v.y1 / h, ay, 1e-6 * std::abs(ay));
}

}  // namespace
}  // namespace hdrive::twin
