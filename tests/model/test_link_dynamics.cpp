// Tracking dynamics (3.14), linearisation (3.15), zero dynamics (3.16).
#include "hdrive/model/analysis/link_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrive/model/rk4.h"
#include "random_state.h"

namespace hdrive {
namespace {

using test::Rng;

TEST(TrackingDynamics, IsThirdRowOf32WithPrescribedAccelerations) {
  // Put r'' = a and theta'' from (3.14) into row 3 of (3.2): the residual must vanish.
  Rng rng(41);
  const Rigid3Params p;
  for (int k = 0; k < 50; ++k) {
    const Vec2 z = rng.vec<2>(-4, 4);
    const Vec2 a = rng.vec<2>(-3, 3);
    const double thdd = tracking_dynamics(p, z, a)(1);
    const Mat3 M = rigid3_mass_matrix(p, z(0));
    const double row3 = M(2, 0) * a(0) + M(2, 1) * a(1) + M(2, 2) * thdd;
    EXPECT_NEAR(row3, rigid3_rhs(p, z(0), z(1), Vec2::Zero())(2), 1e-12);
  }
}

TEST(TrackingDynamics, LinearisationMatchesFiniteDifferences) {
  Rng rng(42);
  const Rigid3Params p;
  for (int k = 0; k < 50; ++k) {
    const Vec2 z0{rng.uniform(-4, 4), rng.uniform(-1, 1)};
    const Vec2 a = rng.vec<2>(-3, 3);
    Mat2 fd;
    const double h = 1e-6;
    for (int j = 0; j < 2; ++j) {
      fd.col(j) = (tracking_dynamics(p, z0 + h * Vec2::Unit(j), a) - tracking_dynamics(p, z0 - h * Vec2::Unit(j), a)) / (2 * h);
    }
    EXPECT_LT((tracking_linearisation(p, a, z0) - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + fd.norm()));
  }
}

TEST(TrackingDynamics, MatchesPrinted315AtOrigin) {
  const Rigid3Params p;
  const double a_x = 1.7;
  const Mat2 A = tracking_linearisation(p, Vec2{a_x, 0.0});
  EXPECT_DOUBLE_EQ(A(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(A(0, 1), 1.0);
  EXPECT_NEAR(A(1, 0), p.m_3 * p.l * a_x / p.I, 1e-12);
  EXPECT_NEAR(A(1, 1), (-p.friction.c_v - p.friction.c_s * (2 / std::numbers::pi) * p.friction.varphi) / p.I, 1e-12);
}

TEST(TrackingDynamics, StabilityDependsOnSignOfAx) {
  Rng rng(43);
  const Rigid3Params p;
  for (int k = 0; k < 100; ++k) {
    const double mag = rng.uniform(0.01, 5.0);
    const double a_y = rng.uniform(-3, 3);
    const auto neg = eigenvalues2(tracking_linearisation(p, Vec2{-mag, a_y}));
    EXPECT_LT(neg(0).real(), 0.0);
    EXPECT_LT(neg(1).real(), 0.0);
    const auto pos = eigenvalues2(tracking_linearisation(p, Vec2{mag, a_y}));
    const double lo = std::min(pos(0).real(), pos(1).real());
    const double hi = std::max(pos(0).real(), pos(1).real());
    EXPECT_LT(lo, 0.0);  // one eigenvalue is always stable (friction)
    EXPECT_GT(hi, 0.0);
    // Characteristic polynomial s^2 - A22 s - A21: the roots' product is -A21 = -m3 l a_x / I.
    EXPECT_NEAR((pos(0) * pos(1)).real(), -p.m_3 * p.l * mag / p.I, 1e-9 * (1 + p.m_3 * p.l * mag / p.I));
  }
}

Vec2 settle(const Rigid3Params& p, Vec2 z) {
  const auto f = [&p](const Vec2& s, const Eigen::Matrix<double, 1, 1>&) { return zero_dynamics(p, s); };
  const Eigen::Matrix<double, 1, 1> none = Eigen::Matrix<double, 1, 1>::Zero();
  return rk4_steps(f, z, none, 20.0, 20000);
}

TEST(ZeroDynamics, RateDecaysAndAngleStopsWhereverItIs) {
  const Rigid3Params p;
  for (double w0 : {-3.0, -0.5, 0.2, 1.0, 2.5}) {
    const Vec2 end = settle(p, Vec2{0.4, w0});
    EXPECT_LT(std::abs(end(1)), 1e-9) << "w0 = " << w0;
    // Friction opposes the rate: the link coasts on in the direction it was turning.
    EXPECT_GT((end(0) - 0.4) * w0, 0.0);
  }
  // Rest angle depends on the initial state: different rates, different angles; shifting the
  // initial angle shifts the rest angle by the same amount (the dynamics do not depend on theta).
  const Vec2 a = settle(p, Vec2{0.0, 1.0});
  const Vec2 b = settle(p, Vec2{0.0, 2.0});
  const Vec2 c = settle(p, Vec2{1.0, 1.0});
  EXPECT_GT(std::abs(a(0) - b(0)), 0.1);
  EXPECT_NEAR(c(0) - a(0), 1.0, 1e-9);
  // Upper bound: with viscous friction alone the link would coast I w0 / c_v; Coulomb only adds drag.
  EXPECT_LT(std::abs(a(0)), p.I * 1.0 / p.friction.c_v);
}

TEST(ZeroDynamics, IsTrackingDynamicsWithoutAcceleration) {
  Rng rng(44);
  const Rigid3Params p;
  for (int k = 0; k < 20; ++k) {
    const Vec2 z = rng.vec<2>(-3, 3);
    EXPECT_EQ(zero_dynamics(p, z), tracking_dynamics(p, z, Vec2::Zero()));
    EXPECT_NEAR(zero_dynamics(p, z)(1), -(p.friction.c_v * z(1) + p.friction.c_s * (2 / std::numbers::pi) * std::atan(p.friction.varphi * z(1))) / p.I, 1e-12);
  }
}

}  // namespace
}  // namespace hdrive
