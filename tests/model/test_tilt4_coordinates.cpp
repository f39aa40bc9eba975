// tilt4 -> link / machine coordinates against the B.1 position vectors and machine_coordinates.h.
#include "hdrive/model/tilt4_coordinates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "random_state.h"
#include "tilt4_reference.h"

namespace hdrive {
namespace {

using test::Rng;

Tilt4State random_state(Rng& rng, const Tilt4Params& p, double phi_max) {
  Tilt4State x;
  x << rng.uniform(-0.3, 0.3), rng.uniform(-phi_max, phi_max), rng.uniform(0.0, 2 * p.D), rng.uniform(-4.0, 4.0),
      rng.vec<4>(-1.5, 1.5);
  if (phi_max == 0.0) {
    x(5) = 0.0;
  }
  return x;
}

TEST(Tilt4Coordinates, LinkStateIsPivotAndLinkOfB1) {
  Rng rng(21);
  const Tilt4Params p;
  for (int k = 0; k < 50; ++k) {
    const Tilt4State x = random_state(rng, p, 0.2);
    const LinkState s = tilt4_link_state(p, x);
    const test::Tilt4Points pts = test::tilt4_points(p, x.head<4>());
    const test::Tilt4Points vel = test::tilt4_point_rates(p, x.head<4>(), x.tail<4>());
    // rigid3 axes: r_x along e1 (machine +Y), r_y along -e2 (machine -X); origin at the beam centre.
    EXPECT_NEAR(s.q(0), pts.x(0), 1e-12);
    EXPECT_NEAR(s.q(1), -pts.x(1), 1e-12);
    EXPECT_NEAR(s.q_dot(0), vel.x(0), 1e-8);
    EXPECT_NEAR(s.q_dot(1), -vel.x(1), 1e-8);
    // The link's centre of mass in rigid3's convention, (r_x + l cos th, r_y + l sin th), is r_p.
    EXPECT_NEAR(s.q(0) + p.L * std::cos(s.q(2)), pts.p(0), 1e-12);
    EXPECT_NEAR(s.q(1) + p.L * std::sin(s.q(2)), -pts.p(1), 1e-12);
    EXPECT_NEAR(s.q_dot(2), -x(7), 1e-15);
  }
}

TEST(Tilt4Coordinates, MachinePositionsAreMotorPositionsOfB1) {
  Rng rng(22);
  const Tilt4Params p;
  const MachineGeometry g{0.5, 0.3};
  for (int k = 0; k < 50; ++k) {
    const Tilt4State x = random_state(rng, p, 0.2);
    const MachinePosition m = tilt4_machine_position(p, g, x);
    const test::Tilt4Points pts = test::tilt4_points(p, x.head<4>());
    EXPECT_NEAR(m.y1, g.y_centre + pts.y1(0), 1e-12);
    EXPECT_NEAR(m.y2, g.y_centre + pts.y2(0), 1e-12);
    // X: distance of the carriage from the beam centre along the beam, offset by x_centre.
    EXPECT_NEAR(m.x - g.x_centre, (pts.x - pts.b).dot(Vec2{-std::sin(x(1)), std::cos(x(1))}), 1e-12);
    // Encoder: link angle relative to the carriage, rigid3 sign.
    EXPECT_NEAR(m.theta, -(x(3) - x(1)), 1e-12);
    // Rates are the time derivatives of the positions.
    const double h = 1e-6;
    Tilt4State xp = x, xm = x;
    xp.head<4>() += h * x.tail<4>();
    xm.head<4>() -= h * x.tail<4>();
    const MachinePosition a = tilt4_machine_position(p, g, xp);
    const MachinePosition b = tilt4_machine_position(p, g, xm);
    const MachinePosition v = tilt4_machine_velocity(p, x);
    EXPECT_NEAR(v.x, (a.x - b.x) / (2 * h), 1e-7);
    EXPECT_NEAR(v.y1, (a.y1 - b.y1) / (2 * h), 1e-7);
    EXPECT_NEAR(v.y2, (a.y2 - b.y2) / (2 * h), 1e-7);
    EXPECT_NEAR(v.theta, (a.theta - b.theta) / (2 * h), 1e-7);
  }
}

TEST(Tilt4Coordinates, UntiltedAgreesWithMachineCoordinates) {
  Rng rng(23);
  const Tilt4Params p;
  const MachineGeometry g{0.5, 0.3};
  for (int k = 0; k < 50; ++k) {
    const Tilt4State x = random_state(rng, p, 0.0);
    const LinkState s = tilt4_link_state(p, x);
    const MachinePosition m = tilt4_machine_position(p, g, x);
    EXPECT_LT((link_from_machine(g, m) - s.q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((link_rate_from_machine(tilt4_machine_velocity(p, x)) - s.q_dot).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Tilt4Coordinates, StateFromLinkRoundTrips) {
  Rng rng(24);
  const Tilt4Params p;
  for (int k = 0; k < 20; ++k) {
    const LinkState s{rng.vec<3>(-0.3, 0.3), rng.vec<3>(-1.0, 1.0)};
    const Tilt4State x = tilt4_state_from_link(p, s);
    EXPECT_EQ(x(1), 0.0);
    EXPECT_EQ(x(5), 0.0);
    const LinkState back = tilt4_link_state(p, x);
    EXPECT_LT((back.q - s.q).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((back.q_dot - s.q_dot).cwiseAbs().maxCoeff(), 1e-15);
  }
}

}  // namespace
}  // namespace hdrive
