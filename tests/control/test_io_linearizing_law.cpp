#include "hdrive/control/io_linearizing_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "control_test_support.h"

namespace hdrive {
namespace {

using test::uniform;

Rigid3State random_state(std::mt19937_64& rng) {
  Rigid3State x;
  x << uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -10.0, 10.0), uniform(rng, -2.0, 2.0),
      uniform(rng, -2.0, 2.0), uniform(rng, -30.0, 30.0);
  return x;
}

void expect_output_accel_is_nu(const Rigid3Params& p, std::mt19937_64& rng, int n) {
  for (int k = 0; k < n; ++k) {
    const Rigid3State x = random_state(rng);
    const Vec2 nu{uniform(rng, -50.0, 50.0), uniform(rng, -50.0, 50.0)};
    const Vec2 u = io_linearizing_currents(p, x, nu);
    const Vec3 qdd = rigid3_accel(p, x, u);
    const double tol = 1e-9 * (1.0 + nu.cwiseAbs().maxCoeff());
    EXPECT_NEAR(qdd(0), nu(0), tol) << "sample " << k;
    EXPECT_NEAR(qdd(1), nu(1), tol) << "sample " << k;
    // The third row of (3.2) predicts the link acceleration the law induces.
    EXPECT_NEAR(qdd(2), io_link_acceleration(p, x, nu), 1e-9 * (1.0 + std::abs(qdd(2)))) << "sample " << k;
  }
}

TEST(IoLinearizingLaw, OutputAccelerationEqualsNuForTable41) {
  std::mt19937_64 rng(20240601);
  expect_output_accel_is_nu(Rigid3Params{}, rng, 500);
}

TEST(IoLinearizingLaw, OutputAccelerationEqualsNuForPerturbedParameters) {
  std::mt19937_64 rng(7);
  for (int s = 0; s < 50; ++s) {
    const Rigid3Params p = test::perturbed_params(rng);
    expect_output_accel_is_nu(p, rng, 20);
  }
}

TEST(IoLinearizingLaw, ForcesSumToCurrentsTimesKm) {
  std::mt19937_64 rng(3);
  const Rigid3Params p;
  for (int k = 0; k < 100; ++k) {
    const Rigid3State x = random_state(rng);
    const Vec2 nu{uniform(rng, -10.0, 10.0), uniform(rng, -10.0, 10.0)};
    const IoLawForces f = io_linearizing_forces(p, x, nu);
    const Vec2 sum = f.feed_forward + f.normal + f.tangential;
    EXPECT_LT((sum - p.k_m * io_linearizing_currents(p, x, nu)).norm(), 1e-9 * (1.0 + sum.norm()));
  }
}

TEST(IoLinearizingLaw, HandDerivedCaseAtThetaZeroAtRest) {
  // theta = 0, theta' = 0, no friction torque: th'' = -m3 l nu_y / I, so
  // k_m i_Y = m_x nu_x and k_m i_X = -m_y nu_y + (m3 l)^2 nu_y / I.
  Rigid3Params p;
  const Rigid3State x = Rigid3State::Zero();
  const Vec2 nu{1.5, -0.7};
  const double ml = p.m_3 * p.l;
  const Vec2 u = io_linearizing_currents(p, x, nu);
  EXPECT_NEAR(u(0), p.m_x * nu(0) / p.k_m, 1e-12);
  EXPECT_NEAR(u(1), (-p.m_y * nu(1) + ml * ml * nu(1) / p.I) / p.k_m, 1e-12);
}

TEST(IoLinearizingLaw, HandDerivedNormalForceAtRestOutputs) {
  // nu = 0, theta = pi/2, spinning link without friction: th'' = 0, so only the normal force acts:
  // k_m i_Y = -(m3 l/2) cos th th'^2 = 0, k_m i_X = m3 l sin th th'^2.
  Rigid3Params p;
  p.friction = BearingFriction{};
  Rigid3State x = Rigid3State::Zero();
  x(2) = std::numbers::pi / 2.0;
  x(5) = 4.0;
  const Vec2 u = io_linearizing_currents(p, x, Vec2::Zero());
  EXPECT_NEAR(u(0), 0.0, 1e-12);
  EXPECT_NEAR(u(1), p.m_3 * p.l * 16.0 / p.k_m, 1e-12);
}

}  // namespace
}  // namespace hdrive
