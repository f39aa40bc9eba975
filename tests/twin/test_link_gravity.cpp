// Link gravity (link_gravity.h): a preferred angle psi, about which the link swings as a pendulum.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <vector>

#include "hdrive/twin/link_gravity.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

TEST(LinkGravity, TorquePullsTowardsThePreferredAngle) {
  const LinkGravity g{1e-3, 0.4};
  EXPECT_EQ(g.on_link(0.4), 0.0);
  EXPECT_GT(g.on_link(0.3), 0.0);
  EXPECT_LT(g.on_link(0.5), 0.0);
  EXPECT_NEAR(g.on_link(0.4 - std::numbers::pi / 2), 1e-3, 1e-18);
}

TEST(LinkGravity, SmallSwingsHaveThePendulumFrequency) {
  // Linearised about theta = psi at rest (velocity terms are second order): theta'' = -T_g
  // (M^-1)_33 (theta - psi), M of (3.2) at psi; omega = sqrt(T_g (M^-1)_33). Amplitude 1e-3 rad:
  // the pendulum's amplitude correction (1 + a^2/16) is 6e-8; the zero crossings are interpolated
  // linearly between 20 kHz samples (error (omega T)^2 ~ 1e-8 of the period): bound 1e-5 relative.
  Rigid3Params p;
  p.friction = {};
  const double psi = 0.7, tg = 1.027e-3, period = 5e-5;
  TwinEffects e;
  e.gravity = LinkGravity{tg, psi};
  auto plant = testing::make_twin(p, e, period);
  LinkState s;
  s.q(2) = psi + 1e-3;
  plant.reset(s);
  const double omega = std::sqrt(tg * rigid3_mass_matrix(p, psi).inverse()(2, 2));
  std::vector<double> crossings;
  double previous = 1e-3;
  for (int k = 1; k < static_cast<int>(6.0 * 2.0 * std::numbers::pi / omega / period); ++k) {
    ASSERT_EQ(plant.step({}, period), PlantStatus::ok);
    const double now = plant.link_state().q(2) - psi;
    if ((previous > 0.0) != (now > 0.0)) crossings.push_back((k - 1 + previous / (previous - now)) * period);
    previous = now;
  }
  ASSERT_GE(crossings.size(), 10u);
  const double measured = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured, 2.0 * std::numbers::pi / omega, 1e-5 * 2.0 * std::numbers::pi / omega);
}

}  // namespace
}  // namespace hdrive::twin
