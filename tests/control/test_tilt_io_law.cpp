// The tilt-aware IO law (tilt_io_law.h) on tilt4 (Appendix B), tested as the rigid law is
// (test_io_linearizing_law.cpp): applied to tilt4's own dynamics (tilt4_accel: M, H, tau, the
// bearing friction and the beam joints) at random states inside the domain, the outputs'
// second derivatives (y, phi, x)'' equal nu to rounding error, and row 4's link acceleration is
// the one the model gives. States near the singularity cos phi = 0 are refused.
#include "hdrive/control/tilt_io_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/LU>

#include "control_test_support.h"
#include "hdrive/control/tilt_high_level_controller.h"
#include "hdrive/model/tilt4_coordinates.h"

namespace hdrive {
namespace {

using test::uniform;

Tilt4State random_state(std::mt19937_64& rng, const Tilt4Params& p, double phi_max) {
  Tilt4State x;
  x << uniform(rng, -0.3, 0.3), uniform(rng, -phi_max, phi_max), uniform(rng, 0.0, 2.0 * p.D), uniform(rng, -10.0, 10.0),
      uniform(rng, -2.0, 2.0), uniform(rng, -1.0, 1.0), uniform(rng, -2.0, 2.0), uniform(rng, -30.0, 30.0);
  return x;
}

/// Table B.2 with every parameter scaled by a random factor, unequal Y motors, bearing friction
/// and beam joints switched on (the terms the law must cancel beyond Appendix B's).
Tilt4Params perturbed_params(std::mt19937_64& rng) {
  Tilt4Params p;
  p.D *= uniform(rng, 0.5, 2.0);
  p.L *= uniform(rng, 0.5, 2.0);
  p.m_Y1 *= uniform(rng, 0.5, 2.0);
  p.m_Y2 *= uniform(rng, 0.5, 2.0);
  p.m_X *= uniform(rng, 0.5, 2.0);
  p.m_p *= uniform(rng, 0.5, 10.0);
  p.m_b *= uniform(rng, 0.5, 2.0);
  p.I_p *= uniform(rng, 0.3, 5.0);
  p.I_b *= uniform(rng, 0.5, 2.0);
  p.k_m *= uniform(rng, 0.5, 2.0);
  p.friction = BearingFriction{uniform(rng, 0.0, 1e-3), uniform(rng, 0.0, 1e-4), uniform(rng, 10.0, 300.0)};
  p.joint_stiffness = uniform(rng, 0.0, 1e5);
  p.joint_damping = uniform(rng, 0.0, 100.0);
  return p;
}

void expect_outputs_follow_nu(const Tilt4Params& p, std::mt19937_64& rng, int n) {
  const TiltIoDomain d;
  for (int k = 0; k < n; ++k) {
    const Tilt4State x = random_state(rng, p, d.phi_max);
    const Vec3 nu{uniform(rng, -50.0, 50.0), uniform(rng, -50.0, 50.0), uniform(rng, -50.0, 50.0)};
    const TiltIoResult r = tilt_io_currents(p, d, x, nu);
    ASSERT_EQ(r.status, ControlStatus::ok) << "sample " << k;
    const Vec4 qdd = tilt4_accel(p, x, r.currents);
    const double tol = 1e-9 * (1.0 + nu.cwiseAbs().maxCoeff());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(qdd(i), nu(i), tol) << "sample " << k << " output " << i;
    // Row 4 of (B.4) predicts the link acceleration the law induces.
    EXPECT_NEAR(qdd(3), r.link_acceleration, 1e-9 * (1.0 + std::abs(qdd(3)))) << "sample " << k;
  }
}

TEST(TiltIoLaw, OutputAccelerationsEqualNuForTableB2) {
  std::mt19937_64 rng(20240618);
  expect_outputs_follow_nu(Tilt4Params{}, rng, 1000);
}

TEST(TiltIoLaw, OutputAccelerationsEqualNuForPerturbedParametersWithJointsAndBearingFriction) {
  std::mt19937_64 rng(18);
  for (int s = 0; s < 50; ++s) expect_outputs_follow_nu(perturbed_params(rng), rng, 20);
}

TEST(TiltIoLaw, DecouplingMatrixIsTheInputPartOfTheOutputAccelerations) {
  // a'' = A u + b: the model's output accelerations are affine in u with slope A = S^-1 T_a, and
  // det A = det T_a / det S = -2 D k_m^3 cos phi / det S.
  std::mt19937_64 rng(5);
  const Tilt4Params p = perturbed_params(rng);
  for (int k = 0; k < 100; ++k) {
    const Tilt4State x = random_state(rng, p, 1.2);
    const Vec3 u{uniform(rng, -5.0, 5.0), uniform(rng, -5.0, 5.0), uniform(rng, -5.0, 5.0)};
    const Mat3 A = tilt_io_decoupling_matrix(p, x.head<4>());
    const Vec3 slope = tilt4_accel(p, x, u).head<3>() - tilt4_accel(p, x, Vec3::Zero()).head<3>();
    EXPECT_LT((slope - A * u).norm(), 1e-9 * (1.0 + slope.norm())) << "sample " << k;
    const Mat4 m = tilt4_mass_matrix(p, x.head<4>());
    const Mat3 S = m.topLeftCorner<3, 3>() - m.block<3, 1>(0, 3) * m.block<1, 3>(3, 0) / m(3, 3);
    const double det = -2.0 * p.D * std::pow(p.k_m, 3) * std::cos(x(1)) / S.determinant();
    EXPECT_NEAR(A.determinant(), det, 1e-9 * std::abs(det)) << "sample " << k;
  }
}

TEST(TiltIoLaw, StatesNearTheSingularityAreRefusedWithoutOutput) {
  const Tilt4Params p;
  const TiltIoDomain d;
  Tilt4State x = Tilt4State::Zero();
  x(2) = p.D;
  const Vec3 nu{1.0, 2.0, 3.0};
  for (const double phi : {std::numbers::pi / 2.0, std::numbers::pi / 2.0 - 1e-9, -std::numbers::pi / 2.0 + 1e-6,
                           d.phi_max * (1.0 + 1e-9), -d.phi_max * (1.0 + 1e-9), 3.0, std::numbers::pi}) {
    x(1) = phi;
    const TiltIoResult r = tilt_io_currents(p, d, x, nu);
    EXPECT_EQ(r.status, ControlStatus::near_singular) << phi;
    EXPECT_EQ(r.currents, Vec3::Zero()) << phi;
    EXPECT_EQ(r.link_acceleration, 0.0) << phi;
  }
  // Just inside the domain the law is defined, and exact.
  x(1) = d.phi_max * (1.0 - 1e-9);
  const TiltIoResult inside = tilt_io_currents(p, d, x, nu);
  ASSERT_EQ(inside.status, ControlStatus::ok);
  EXPECT_LT((tilt4_accel(p, x, inside.currents).head<3>() - nu).norm(), 1e-9 * (1.0 + nu.norm()));
  // Non-finite state or nu: invalid_input.
  x(1) = 0.0;
  x(6) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(tilt_io_currents(p, d, x, nu).status, ControlStatus::invalid_input);
  x(6) = 0.0;
  EXPECT_EQ(tilt_io_currents(p, d, x, Vec3{0.0, std::numeric_limits<double>::infinity(), 0.0}).status,
            ControlStatus::invalid_input);
  EXPECT_NE(std::string(describe(ControlStatus::near_singular)).find("cos"), std::string::npos);
}

TEST(TiltIoLaw, HandDerivedCaseUntiltedAtRest) {
  // phi = 0, theta = pi/2 (link along e2, the beam), at rest, no friction or joints: H = 0 and
  // M_al = (-m_p L, m_p L e sin(rel), m_p L cos(rel)) = (-m_p L, 0, 0) at x = D. So only y couples
  // with the link: S_yy = M11 - (m_p L)^2 / M44 and i_Y1 = i_Y2 = S_yy nu_y / (2 k_m), the phi
  // row M22 nu_phi = D k_m (i_Y1 - i_Y2), the x row (m_X + m_p) nu_x = k_m i_X.
  const Tilt4Params p;
  Tilt4State x = Tilt4State::Zero();
  x(2) = p.D;
  x(3) = std::numbers::pi / 2.0;
  const Vec3 nu{1.5, -0.4, 0.7};
  const TiltIoResult r = tilt_io_currents(p, TiltIoDomain{}, x, nu);
  const Mat4 m = tilt4_mass_matrix(p, x.head<4>());
  const double mL = p.m_p * p.L;
  const double s_yy = m(0, 0) - mL * mL / m(3, 3);
  const double turn = m(1, 1) * nu(1) / (p.D * p.k_m);
  EXPECT_NEAR(r.currents(0), 0.5 * (s_yy * nu(0) / p.k_m + turn), 1e-12);
  EXPECT_NEAR(r.currents(1), 0.5 * (s_yy * nu(0) / p.k_m - turn), 1e-12);
  EXPECT_NEAR(r.currents(2), (p.m_X + p.m_p) * nu(2) / p.k_m, 1e-12);
}

TEST(TiltIoLaw, MeasuredStateIsTheInverseOfTheMachineMapping) {
  std::mt19937_64 rng(11);
  const Tilt4Params p = perturbed_params(rng);
  const MachineGeometry g;
  for (int k = 0; k < 500; ++k) {
    const Tilt4State x = random_state(rng, p, 1.2);
    Tilt4State back;
    ASSERT_TRUE(tilt4_state_from_machine(p, g, tilt4_machine_position(p, g, x), tilt4_machine_velocity(p, x), back));
    const Tilt4State diff = back - x;
    EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-12 * (1.0 + x.cwiseAbs().maxCoeff())) << "sample " << k;
  }
  // Y1 - Y2 no tilt explains (|Y1 - Y2| >= 2 D) or a non-finite value: refused, x untouched.
  Tilt4State x = Tilt4State::Constant(7.0);
  const MachinePosition v{};
  EXPECT_FALSE(tilt4_state_from_machine(p, g, MachinePosition{0.3, 0.5 + p.D, 0.5 - p.D, 0.0}, v, x));
  EXPECT_FALSE(tilt4_state_from_machine(p, g, MachinePosition{0.3, 0.5, std::numeric_limits<double>::quiet_NaN(), 0.0}, v, x));
  EXPECT_EQ(x, Tilt4State::Constant(7.0));
}

TEST(TiltHighLevelController, ReferenceMapsLinkCoordinatesToTheOutputs) {
  // o_ref = (r_x, 0, D - r_y): at phi = 0 tilt4_link_state gives r_x = y, r_y = -(x - D).
  const Tilt4Params p;
  TrajectorySample ref;
  ref.position = Vec2{0.1, -0.2};
  ref.velocity = Vec2{0.3, 0.4};
  ref.acceleration = Vec2{-1.0, 2.0};
  const TiltReference r = tilt_reference(p, ref);
  Tilt4State x = Tilt4State::Zero();
  x.head<3>() = r.position;
  x.segment<3>(4) = r.velocity;
  const LinkState s = tilt4_link_state(p, x);
  EXPECT_NEAR(s.q(0), ref.position(0), 1e-15);
  EXPECT_NEAR(s.q(1), ref.position(1), 1e-15);
  EXPECT_NEAR(s.q_dot(0), ref.velocity(0), 1e-15);
  EXPECT_NEAR(s.q_dot(1), ref.velocity(1), 1e-15);
  EXPECT_EQ(r.acceleration, (Vec3{-1.0, 0.0, -2.0}));
}

TEST(TiltHighLevelController, RegulatesTheTiltOnTheExactModelWithThePolesOfTheRigidLaw) {
  // Direct drive on tilt4 (RK4, the law's own model, no joints: the free beam of Appendix B),
  // measured feedback: from an initial tilt phi0 and offsets the errors follow
  // e'' + k0 e' + k1 e = 0 up to the sample-and-hold of the currents, i.e. e(t) = e0 (1 + 50 t)
  // e^{-50 t} for Table 4.1's gains. The zero-order hold of nu acts as a delay of T/2, which
  // moves the response by about k0 T / 2 = 0.5 % of e0 at 10 kHz; 1 % leaves a factor 2 for the
  // law's drift terms changing within a period (the link turning at 3 rad/s).
  const Tilt4Params p;
  TiltHighLevelConfig c;
  c.model = p;
  c.feedback = FeedbackSource::measured;
  c.sample_period = 1e-4;
  TiltHighLevelController law(c);
  Tilt4State x = Tilt4State::Zero();
  x << 0.01, 0.02, p.D - 0.01, 0.5, 0.0, 0.0, 0.0, 3.0;
  const Vec3 e0{0.01, 0.02, -0.01};
  TrajectorySample rest;  // r = 0 at rest: o_ref = (0, 0, D)
  law.reset(x);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * c.sample_period;
    const Vec3 continuous = e0 * (1.0 + 50.0 * t) * std::exp(-50.0 * t);
    const Vec3 e{x(0), x(1), x(2) - p.D};
    worst = std::max(worst, ((e - continuous).array() / e0.array()).abs().maxCoeff());
    const TiltHighLevelOutput o = law.step(x, rest);
    ASSERT_EQ(o.status, ControlStatus::ok);
    x = rk4_step([&p](const Tilt4State& s, const Vec3& u) { return tilt4_derivative(p, s, u); }, x, o.currents,
                 c.sample_period);
  }
  EXPECT_LT(worst, 0.01);
  // After 0.3 s the continuous tilt is (1 + 15) e^-15 phi0 = 9.8e-8 rad: regulated to 0 directly.
  EXPECT_LT(std::abs(x(1)), (16.0 * std::exp(-15.0) + 0.01) * 0.02);
}

}  // namespace
}  // namespace hdrive
