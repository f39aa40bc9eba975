// Axis friction (axis_friction.h): the Stribeck curve's signature on a driven axis.
#include <gtest/gtest.h>

#include <cmath>

#include "hdrive/twin/axis_friction.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

constexpr double kPeriod = 5e-4;

TwinEffects x_friction() {
  TwinEffects e;
  e.friction[0] = AxisFriction{6.0, 8.0, 0.005, 15.0};
  return e;
}

/// X velocity after `seconds` of a constant force f [N] on the X motor, from rest.
double x_velocity_after(double f, double seconds) {
  const Rigid3Params p = testing::decoupled_rigid3();
  auto plant = testing::make_twin(p, x_friction(), kPeriod, 8);
  const MachineCurrents u{f / p.k_m, 0.0, 0.0};
  for (int k = 0; k < static_cast<int>(seconds / kPeriod); ++k) EXPECT_EQ(plant.step(u, kPeriod), PlantStatus::ok);
  return plant.base().machine_velocity().x;
}

TEST(AxisFriction, StribeckCurveFallsFromStictionToCoulombThenRisesViscously) {
  const AxisFriction f{6.0, 8.0, 0.005, 15.0};
  EXPECT_DOUBLE_EQ(f.level(0.0), 8.0);
  EXPECT_NEAR(f.level(0.05), 6.0, 2.0 * std::exp(-100.0) + 1e-15);  // (F_s - F_c) e^{-(v/v_s)^2}
  EXPECT_NEAR(f.force(0.2, 1e-4), 6.0 + 15.0 * 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(f.force(-0.2, 1e-4), -f.force(0.2, 1e-4));  // odd
}

TEST(AxisFriction, ADrivenAxisReachesTheVelocityWhereForceEqualsCoulombPlusViscous) {
  // k_m i = F_c + F_v v_inf with v_inf = 0.2 m/s (far above v_s and v_eps, so the Stribeck term is
  // e^{-1600} and tanh is 1). The approach is first order with time constant m_y / F_v = 0.70 s:
  // after 10 s the gap is 0.2 e^{-14.3} = 1.2e-7 m/s; the held-force update is exact at constant v.
  const double v = x_velocity_after(6.0 + 15.0 * 0.2, 10.0);
  EXPECT_NEAR(v, 0.2, 2e-7);
}

TEST(AxisFriction, BelowTheStictionLevelTheAxisOnlyCreeps) {
  // F = 7 N lies between F_c = 6 and F_s = 8. A steady creep v_c solves level(v) tanh(v/v_eps) +
  // F_v v = F; for v <= v_s / 10, level(v) >= 6 + 2 e^{-0.01} = 7.98, so v_c <= v_eps atanh(7/7.98)
  // = 1.36e-4 m/s. Without friction the axis would reach 7 N / 10.47 kg * 2 s = 1.3 m/s.
  const double v = std::abs(x_velocity_after(7.0, 2.0));
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 1e-4 * std::atanh(7.0 / 7.98));
}

TEST(AxisFriction, AboveTheStictionLevelItBreaksAway) {
  // F = 9 N > F_s: no creep solution below v_s; the axis runs away to v_inf = (9 - 6) / 15 = 0.2.
  EXPECT_GT(std::abs(x_velocity_after(9.0, 2.0)), 0.1);
}

TEST(AxisFriction, TooLongASubStepIsRefusedWithTheCountNeeded) {
  // One sub-step at 2 kHz: h * F_s / (v_eps m) = 5e-4 * 8e4 / 10.47 = 3.8 > 2 (explicit update unstable).
  EXPECT_THROW((void)testing::make_twin(testing::decoupled_rigid3(), x_friction(), kPeriod, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::twin
