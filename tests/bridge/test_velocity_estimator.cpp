// Velocity filter: closed-form response to a constant-velocity ramp.
#include "hdrive/bridge/velocity_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hdrive::bridge {
namespace {

TEST(VelocityEstimator, PoleIsTheStepInvariantFirstOrderLowPass) {
  const VelocityEstimator f(1e-3, 50.0);
  EXPECT_NEAR(f.pole(), std::exp(-2.0 * std::numbers::pi * 50.0 * 1e-3), 1e-15);
}

TEST(VelocityEstimator, RampGivesOneMinusPolePowerResponse) {
  // Positions p_k = p0 + v k T. Difference quotients are all v; with v_0 = 0 after seeding,
  // v_n = v (1 - a^n).
  const double T = 5e-4;
  VelocityEstimator f(T, 100.0);
  const double a = std::exp(-2.0 * std::numbers::pi * 100.0 * T);
  const double vel[kEncoders] = {0.2, -0.1, 0.05, 3.0};
  for (int k = 0; k <= 400; ++k) {
    VelocityEstimator::Values p{};
    for (int i = 0; i < kEncoders; ++i) p[i] = 0.3 + vel[i] * k * T;
    const auto& v = f.update(p);
    for (int i = 0; i < kEncoders; ++i) {
      EXPECT_NEAR(v[i], vel[i] * (1.0 - std::pow(a, k)), 1e-9) << "k " << k << " channel " << i;
    }
  }
  for (int i = 0; i < kEncoders; ++i) EXPECT_NEAR(f.velocity()[i], vel[i], 1e-9);
}

TEST(VelocityEstimator, ResetSeedsAgain) {
  VelocityEstimator f(1e-3, 100.0);
  f.update({0.0, 0.0, 0.0, 0.0});
  f.update({1.0, 1.0, 1.0, 1.0});
  EXPECT_GT(f.velocity()[0], 0.0);
  f.reset();
  const auto& v = f.update({5.0, 5.0, 5.0, 5.0});  // a jump across reset is not a velocity
  for (double x : v) EXPECT_EQ(x, 0.0);
}

}  // namespace
}  // namespace hdrive::bridge
