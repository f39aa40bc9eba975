// LuGre bearing (lugre_friction.h): steady state, the deflection bound, stick-slip, and the
// link's stiction in the twin (it stops short of its preferred angle, Appendix A's remaining error).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrive/twin/lugre_friction.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

// The parameters of the 1995 paper's examples (section 3): sigma0 = 1e5 N/m, sigma1 = sqrt(1e5),
// sigma2 = 0.4, F_c = 1 N, F_s = 1.5 N, v_s = 0.001 m/s.
LuGreParams paper() { return LuGreParams{1e5, std::sqrt(1e5), 0.4, 1.0, 1.5, 0.001}; }

TEST(LuGre, SlidingAtConstantRateGivesTheStribeckCurve) {
  // z relaxes to z_ss = g(v) sgn(v) / sigma0 at rate sigma0 |v| / g(v); the update is that
  // exponential exactly, so after 50 time constants only rounding is left.
  for (double v : {-0.01, 0.0005, 0.002, 0.3}) {
    LuGreFriction f(paper());
    const double a = paper().sigma0 * std::abs(v) / paper().level(v);
    const double h = 1e-4;
    double torque = 0.0;
    for (int k = 0; k < static_cast<int>(50.0 / (a * h)) + 1; ++k) torque = f.step(v, h);
    EXPECT_NEAR(torque, paper().steady_state(v), 1e-12 * paper().stiction) << "v = " << v;
  }
  EXPECT_NEAR(paper().steady_state(1e-6), 1.5, 1e-6);  // at rest: the static level
}

TEST(LuGre, TheDeflectionNeverExceedsStictionOverSigma0WhateverTheStep) {
  // Property 1 of the paper: |z| <= F_s / sigma0. The exact update is a convex combination of z
  // and z_ss, |z_ss| <= F_s / sigma0, so it holds for every step size, even 1 s (a h ~ 1e8).
  LuGreFriction f(paper());
  double v = 0.0;
  for (int k = 0; k < 20000; ++k) {
    v = 0.7 * std::sin(0.37 * k) + 0.3 * std::sin(2.3 * k);
    (void)f.step(v, k % 2 == 0 ? 1e-5 : 1.0);
    ASSERT_LE(std::abs(f.deflection()), paper().stiction / paper().sigma0 * (1.0 + 1e-15));
  }
}

/// The paper's stick-slip experiment: a unit mass pulled through a spring k = 2 N/m whose end moves
/// at v_d = 0.1 m/s. Returns the fraction of the last 10 s spent stuck (|v| < 1e-3 v_d) and the
/// peak velocity there.
struct StickSlip {
  double stuck_fraction;
  double peak_velocity;
};
StickSlip drag(const LuGreParams& p) {
  constexpr double m = 1.0, k = 2.0, v_d = 0.1, h = 1e-4, t_end = 30.0;
  LuGreFriction f(p);
  double x = 0.0, v = 0.0;
  int stuck = 0, counted = 0;
  double peak = 0.0;
  for (int i = 0; i < static_cast<int>(t_end / h); ++i) {
    const double t = i * h;
    const double friction = f.step(v, h);
    v += h * (k * (v_d * t - x) - friction) / m;
    x += h * v;
    if (t > t_end - 10.0) {
      ++counted;
      stuck += std::abs(v) < 1e-3 * v_d ? 1 : 0;
      peak = std::max(peak, v);
    }
  }
  return {static_cast<double>(stuck) / counted, peak};
}

TEST(LuGre, StictionMakesTheDraggedMassStickAndSlip) {
  // With F_s > F_c the mass sticks until the spring force reaches the breakaway level, then slips
  // faster than the drive (the falling Stribeck curve) and sticks again: part of every cycle at
  // rest, peaks above v_d. Without stiction (F_s = F_c) the same set-up slides steadily at v_d after
  // its transient: no time at rest, no overshoot of v_d by more than the transient's remainder.
  const StickSlip with = drag(paper());
  EXPECT_GT(with.stuck_fraction, 0.1);
  EXPECT_GT(with.peak_velocity, 1.5 * 0.1);
  LuGreParams no_stiction = paper();
  no_stiction.stiction = no_stiction.coulomb;
  const StickSlip without = drag(no_stiction);
  EXPECT_EQ(without.stuck_fraction, 0.0);
  EXPECT_LT(without.peak_velocity, 1.1 * 0.1);
}

// The twin's link: a bearing with stiction and gravity pulling towards psi = 0.
TwinEffects link_effects(double gravity_torque, bool lugre) {
  TwinEffects e;
  e.gravity = LinkGravity{gravity_torque, 0.0};
  if (lugre) e.bearing = LuGreParams{1.3, 0.047, 1.736e-5, 2.656e-4, 4.0e-4, 0.02};
  return e;
}

/// Releases the link at rest at theta0 with the carriages free; returns (theta, theta') after 20 s.
std::pair<double, double> release(const TwinEffects& e, double theta0) {
  Rigid3Params p;  // Table 4.1, so the link inertia and coupling are the report's
  p.friction = {};
  const double period = 5e-4;
  auto plant = testing::make_twin(p, e, period, 8);
  LinkState s;
  s.q(2) = theta0;
  plant.reset(s);
  for (int k = 0; k < 40000; ++k) EXPECT_EQ(plant.step({}, period), PlantStatus::ok);
  return {plant.link_state().q(2), plant.link_state().q_dot(2)};
}

TEST(LuGre, TheLinkSticksWhereGravityIsBelowTheCoulombLevel) {
  // theta0 = 0.3 rad from psi with T_g sin(0.3) = 0.5 F_c: no sliding equilibrium exists (sliding
  // needs at least F_c), the bearing holds the link after a presliding deflection of the order
  // T / sigma0 = 1e-4 rad. Without the bearing the same torque swings it through psi.
  const double tg = 0.5 * 2.656e-4 / std::sin(0.3);
  const auto [theta, rate] = release(link_effects(tg, true), 0.3);
  EXPECT_LT(std::abs(rate), 1e-6);
  EXPECT_NEAR(theta, 0.3, 0.01);
  const auto [free_theta, free_rate] = release(link_effects(tg, false), 0.3);
  EXPECT_GT(std::abs(free_theta - 0.3) + std::abs(free_rate), 0.1);
}

TEST(LuGre, AboveStictionTheLinkSlidesAndComesToRestWithinTheStictionBand) {
  // T_g = 4 F_s: released at 1 rad it slides. At rest the bearing holds sigma0 z = T_g sin(psi -
  // theta) with |sigma0 z| <= F_s (Property 1), so |theta - psi| <= asin(F_s / T_g) = 0.2527 rad:
  // the "remaining error" of Appendix A.
  const double fs = 4.0e-4;
  const auto [theta, rate] = release(link_effects(4.0 * fs, true), 1.0);
  EXPECT_LT(std::abs(rate), 1e-4);
  EXPECT_LT(std::abs(theta), std::asin(0.25));
  EXPECT_LT(theta, 1.0 - 0.1);  // it did move
}

}  // namespace
}  // namespace hdrive::twin
