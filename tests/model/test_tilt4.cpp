// tilt4 (Appendix B): M and H against an independent Lagrangian, (B.5)-(B.7) term by term,
// energy conservation, power balance and the rigid3 limit.
#include "hdrive/model/tilt4.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <vector>

#include "hdrive/model/rk4.h"
#include "hdrive/model/tilt4_coordinates.h"
#include "random_state.h"
#include "tilt4_reference.h"

namespace hdrive {
namespace {

using test::Rng;

/// Unequal Y masses and a nonzero beam inertia so that every term of (B.5) is exercised.
Tilt4Params asymmetric_params() {
  Tilt4Params p;
  p.m_Y1 = 9.5;
  p.m_Y2 = 8.7;
  return p;
}

Vec4 random_q(Rng& rng, const Tilt4Params& p) {
  return Vec4{rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), rng.uniform(0.0, 2.0 * p.D), rng.uniform(-4.0, 4.0)};
}

/// (B.5) as printed (except M42, see below), with 1/1250 = I_p, m_b D^2/3 = I_b and "m_x" read as m_X.
Mat4 printed_b5(const Tilt4Params& p, const Vec4& q) {
  const double s = std::sin(q(1)), c = std::cos(q(1)), st = std::sin(q(3)), ct = std::cos(q(3));
  const double x = q(2), D = p.D, L = p.L, mp = p.m_p, mX = p.m_X;
  Mat4 m;
  m(0, 0) = p.m_Y1 + p.m_Y2 + mX + p.m_b + mp;
  m(0, 1) = (p.m_Y1 - p.m_Y2) * D * c + (mX + mp) * (D - x) * c;
  m(0, 2) = -(mX + mp) * s;
  m(0, 3) = -mp * L * st;
  m(1, 0) = m(0, 1);
  m(1, 1) = (mp + p.m_Y1 + p.m_Y2 + mX) * D * D + p.I_b - 2 * mp * x * D + mX * x * x + mp * x * x - 2 * mX * x * D;
  m(1, 2) = 0.0;
  m(1, 3) = mp * L * st * c * (x - D) + mp * L * ct * s * (D - x);
  m(2, 0) = m(0, 2);
  m(2, 1) = 0.0;
  m(2, 2) = mX + mp;
  m(2, 3) = mp * L * (st * s + ct * c);
  m(3, 0) = m(0, 3);
  // M42 is printed as m_p L (x-D) sin(th) cos(phi) - m_p L cos(th) sin(phi) (D-x), which is
  // m_p L (x-D) sin(th + phi) and breaks the symmetry with M24 = m_p L (x-D) sin(th - phi): a sign
  // error in the print (the Lagrangian test above confirms M24). Use the symmetric entry.
  m(3, 1) = m(1, 3);
  m(3, 2) = m(2, 3);
  m(3, 3) = mp * L * L + p.I_p;
  return m;
}

TEST(Tilt4, MassMatrixMatchesKineticEnergyOfB2) {
  Rng rng(11);
  const Tilt4Params p = asymmetric_params();
  for (int k = 0; k < 50; ++k) {
    const Vec4 q = random_q(rng, p);
    const Mat4 ref = test::reference_mass_matrix(p, q);
    EXPECT_LT((tilt4_mass_matrix(p, q) - ref).cwiseAbs().maxCoeff(), 1e-6) << q.transpose();
    const Vec4 qd = rng.vec<4>(-2.0, 2.0);
    EXPECT_NEAR(tilt4_kinetic_energy(p, q, qd), test::reference_kinetic_energy(p, q, qd), 1e-7);
  }
}

TEST(Tilt4, MassMatrixMatchesPrintedB5) {
  Rng rng(12);
  const Tilt4Params p = asymmetric_params();
  for (int k = 0; k < 50; ++k) {
    const Vec4 q = random_q(rng, p);
    const Mat4 diff = tilt4_mass_matrix(p, q) - printed_b5(p, q);
    EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-12) << diff;
  }
}

TEST(Tilt4, MassMatrixPartialsMatchFiniteDifferences) {
  Rng rng(13);
  const Tilt4Params p = asymmetric_params();
  const double h = 1e-6;
  for (int n = 0; n < 20; ++n) {
    const Vec4 q = random_q(rng, p);
    for (int k = 0; k < 4; ++k) {
      const Mat4 fd = (tilt4_mass_matrix(p, q + h * Vec4::Unit(k)) - tilt4_mass_matrix(p, q - h * Vec4::Unit(k))) / (2 * h);
      EXPECT_LT((tilt4_mass_matrix_partial(p, q, k) - fd).cwiseAbs().maxCoeff(), 1e-7) << "k = " << k;
    }
  }
}

/// H = d/dt(dT/dq') - dT/dq at q'' = 0 from the reference T only: dT/dq' = M_ref(q) q' with
/// M_ref from T's polarisation, d/dt M_ref and dT/dq by central differences along q' and q.
Vec4 lagrangian_bias(const Tilt4Params& p, const Vec4& q, const Vec4& qd) {
  const double g = 1e-4;
  const Mat4 m_dot = (test::reference_mass_matrix(p, q + g * qd) - test::reference_mass_matrix(p, q - g * qd)) / (2 * g);
  Vec4 dT_dq;
  for (int i = 0; i < 4; ++i) {
    dT_dq(i) = (test::reference_kinetic_energy(p, q + g * Vec4::Unit(i), qd) -
                test::reference_kinetic_energy(p, q - g * Vec4::Unit(i), qd)) / (2 * g);
  }
  return m_dot * qd - dT_dq;
}

TEST(Tilt4, BiasMatchesLagrangianOfB2) {
  Rng rng(14);
  const Tilt4Params p = asymmetric_params();
  for (int k = 0; k < 30; ++k) {
    const Vec4 q = random_q(rng, p);
    const Vec4 qd = rng.vec<4>(-2.0, 2.0);
    const Vec4 ref = lagrangian_bias(p, q, qd);
    EXPECT_LT((tilt4_bias(p, q, qd) - ref).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + ref.norm())) << k
        << "H = " << tilt4_bias(p, q, qd).transpose() << " ref = " << ref.transpose();
  }
}

/// (B.6) as printed, with its phi''^2 read as phi'^2.
Vec4 printed_b6(const Tilt4Params& p, const Vec4& q, const Vec4& qd) {
  const double s = std::sin(q(1)), c = std::cos(q(1)), st = std::sin(q(3)), ct = std::cos(q(3));
  const double x = q(2), D = p.D, L = p.L, mp = p.m_p, mX = p.m_X;
  const double pd = qd(1), xd = qd(2), td = qd(3);
  Vec4 h;
  h(0) = (p.m_Y1 - p.m_Y2) * D * s * pd * pd + mX * s * pd * pd * (D - x) + mp * s * pd * pd * (D - x) +
         2 * (mX + mp) * c * pd * xd + mp * L * ct * td * td;
  h(1) = mp * L * td * td * c * ct * (D - x) + mp * L * td * td * s * st * (D - x) + 2 * mp * xd * pd * (D - x) +
         2 * mX * xd * pd * (D - x);
  h(2) = mp * L * td * td * (st * c - ct * s) + (mX + mp) * pd * pd * (x - D);
  h(3) = mp * L * pd * pd * (st * s + ct * c) * (x - D) + 2 * mp * L * xd * pd * (ct * s - st * c);
  return h;
}

TEST(Tilt4, BiasIsPrintedB6WithOppositeSign) {
  // (B.6) is -H for the convention M q'' + H = Q of (B.4) (checked against the Lagrangian above).
  Rng rng(15);
  const Tilt4Params p = asymmetric_params();
  for (int k = 0; k < 30; ++k) {
    const Vec4 q = random_q(rng, p);
    const Vec4 qd = rng.vec<4>(-2.0, 2.0);
    EXPECT_LT((tilt4_bias(p, q, qd) + printed_b6(p, q, qd)).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Tilt4, InputMatrixIsB7WithKm) {
  Rng rng(16);
  const Tilt4Params p;
  for (int k = 0; k < 10; ++k) {
    const Vec4 q = random_q(rng, p);
    // Q = sum (d r_i / d q)^T F_i (B.3) with F_Y along e1 and F_X = k_m i_X n, by finite differences.
    const Vec3 u = rng.vec<3>(-2.0, 2.0);
    const Vec2 n{-std::sin(q(1)), std::cos(q(1))};
    const Vec2 fy1{p.k_m * u(0), 0.0}, fy2{p.k_m * u(1), 0.0}, fx = p.k_m * u(2) * n;
    Vec4 Q;
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6;
      const test::Tilt4Points a = test::tilt4_points(p, q + h * Vec4::Unit(j));
      const test::Tilt4Points b = test::tilt4_points(p, q - h * Vec4::Unit(j));
      Q(j) = ((a.y1 - b.y1).dot(fy1) + (a.y2 - b.y2).dot(fy2) + (a.x - b.x).dot(fx)) / (2 * h);
    }
    EXPECT_LT((tilt4_input_matrix(p, q) * u - Q).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(Tilt4, EnergyIsConservedWithoutInputAndFriction) {
  Rng rng(17);
  const Tilt4Params p;
  const auto f = [&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); };
  for (int k = 0; k < 5; ++k) {
    Tilt4State x;
    x << random_q(rng, p), rng.vec<4>(-1.0, 1.0);
    x(7) = rng.uniform(-20.0, 20.0);  // a fast link
    const double t0 = tilt4_kinetic_energy(p, x.head<4>(), x.tail<4>());
    for (int i = 0; i < 2000; ++i) {
      x = rk4_step(f, x, Vec3::Zero().eval(), 5e-4);
    }
    EXPECT_NEAR(tilt4_kinetic_energy(p, x.head<4>(), x.tail<4>()), t0, 1e-8 * t0);
  }
}

TEST(Tilt4, PowerBalanceWithInputsAndFriction) {
  // dT/dt = q'^T (tau u + Q_f); friction power -tau_f(w) w is never positive.
  Rng rng(18);
  Tilt4Params p;
  p.friction = BearingFriction{0.3320 * 8e-4, 0.0217 * 8e-4, 100.0};
  const auto f = [&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); };
  for (int k = 0; k < 20; ++k) {
    Tilt4State x;
    x << random_q(rng, p), rng.vec<4>(-1.0, 1.0);
    const Vec3 u = rng.vec<3>(-3.0, 3.0);
    const double h = 1e-5;
    const Tilt4State xp = rk4_step(f, x, u, h);
    const Tilt4State xm = rk4_step(f, x, u, -h);
    const double dT = (tilt4_kinetic_energy(p, xp.head<4>(), xp.tail<4>()) -
                       tilt4_kinetic_energy(p, xm.head<4>(), xm.tail<4>())) / (2 * h);
    const Vec4 qd = x.tail<4>();
    const double power = qd.dot(tilt4_input_matrix(p, x.head<4>()) * u + tilt4_friction_force(p, qd));
    EXPECT_NEAR(dT, power, 1e-6 * (1.0 + std::abs(power)));
    EXPECT_LE(qd.dot(tilt4_friction_force(p, qd)), 0.0);
  }
}

TEST(Tilt4, EquivalentRigid3Params) {
  const Tilt4Params p;
  const Rigid3Params r = rigid3_equivalent(p);
  EXPECT_DOUBLE_EQ(r.m_x, (3 * 9.12 + 32.08 + 0.04) / 2);
  EXPECT_DOUBLE_EQ(r.m_y, 9.12 + 0.04);
  EXPECT_DOUBLE_EQ(r.I, 0.04 * 0.15 * 0.15 + 8e-4);
  EXPECT_DOUBLE_EQ(r.l, 0.15);
  EXPECT_DOUBLE_EQ(r.m_3, 0.04);
  EXPECT_DOUBLE_EQ(r.k_m, 74.4);
}

TEST(Tilt4, UntiltedAtBeamCentreEqualsRigid3) {
  // At x = D, phi = phi' = 0, i_Y1 = i_Y2 the beam tilts only under the bearing reaction and tilt4 reduces to
  // (3.2). At phi = phi' = 0 the link-rate map of tilt4_coordinates.h is linear in the rates, so
  // applying it to (q, q'') gives the link accelerations.
  Rng rng(19);
  Tilt4Params p;
  p.friction = BearingFriction{0.3320 * 8e-4, 0.0217 * 8e-4, 100.0};
  const Rigid3Params r = rigid3_equivalent(p);
  for (int k = 0; k < 100; ++k) {
    Tilt4State x;
    x << rng.uniform(-0.3, 0.3), 0.0, p.D, rng.uniform(-7.0, 7.0),  //
        rng.uniform(-1.0, 1.0), 0.0, rng.uniform(-1.0, 1.0), rng.uniform(-10.0, 10.0);
    const double i_y = rng.uniform(-3.0, 3.0);
    const double i_x = rng.uniform(-3.0, 3.0);
    const Vec4 qdd = tilt4_accel(p, x, Vec3{i_y, i_y, i_x});
    // The beam takes the bearing reaction +tau_f(theta' - phi') (tilt4.h); rigid3 has no beam
    // rotation, so only that tilt acceleration is extra. At x = D it does not couple back.
    const double reaction = p.friction.torque(x(7)) / tilt4_mass_matrix(p, x.head<4>())(1, 1);
    EXPECT_NEAR(qdd(1), reaction, 1e-12);
    Tilt4State acc_state;
    acc_state << x.head<4>(), qdd;
    const LinkState link_acc = tilt4_link_state(p, acc_state);
    const LinkState link = tilt4_link_state(p, x);
    Rigid3State xr;
    xr << link.q, link.q_dot;
    const Vec3 expected = rigid3_accel(r, xr, Vec2{i_y, i_x});
    EXPECT_LT((link_acc.q_dot - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.norm()))
        << link_acc.q_dot.transpose() << " vs " << expected.transpose();
  }
}

/// Beam joints with a 20 Hz undamped tilt frequency at the symmetric point and damping ratio zeta.
Tilt4Params jointed(double zeta, double& omega) {
  Tilt4Params p;
  const double m22 = tilt4_mass_matrix(p, Vec4{0.0, 0.0, p.D, 0.0})(1, 1);
  omega = 2.0 * std::numbers::pi * 20.0;
  p.joint_stiffness = omega * omega * m22;
  p.joint_damping = 2.0 * zeta * std::sqrt(p.joint_stiffness * m22);
  return p;
}

// A released tilt rings at sqrt(k_phi / M22) sqrt(1 - zeta^2) and decays by e^{-zeta omega T_d}
// per period: at the symmetric point (x = D, theta = 0, equal Y masses) phi is decoupled from y, x
// and theta in M, and at 1e-4 rad the velocity terms are 1e-8 of the spring's.
TEST(Tilt4, BeamJointsRingAtTheirFrequencyWithTheirDamping) {
  double omega = 0.0;
  const Tilt4Params p = jointed(0.05, omega);
  const auto f = [&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); };
  Tilt4State x = Tilt4State::Zero();
  x(1) = 1e-4;
  x(2) = p.D;
  const double h = 1e-5;
  std::vector<double> up_crossings, peaks;  // [s] phi crossing zero upwards; phi at its maxima
  double prev = x(1), prev_rate = 0.0;
  for (int k = 1; k <= 50000; ++k) {
    x = rk4_step(f, x, Vec3(Vec3::Zero()), h);
    if (prev < 0.0 && x(1) >= 0.0) up_crossings.push_back((k - 1 + prev / (prev - x(1))) * h);
    if (prev_rate > 0.0 && x(5) <= 0.0) peaks.push_back(x(1));
    prev = x(1);
    prev_rate = x(5);
  }
  const double zeta = 0.05, wd = omega * std::sqrt(1.0 - zeta * zeta), period = 2.0 * std::numbers::pi / wd;
  ASSERT_GE(up_crossings.size(), 8u);
  EXPECT_NEAR((up_crossings.back() - up_crossings.front()) / static_cast<double>(up_crossings.size() - 1), period, 1e-6 * period);
  ASSERT_GE(peaks.size(), 3u);
  // The sampled maxima lie within h of the true ones: phi changes there by (wd h)^2 / 2 = 8e-6.
  EXPECT_NEAR(peaks[2] / peaks[1], std::exp(-zeta * omega * period), 2e-5);
  EXPECT_NEAR(x(0), 0.0, 1e-12);  // y and x stay: no coupling at the symmetric point
  EXPECT_NEAR(x(2), p.D, 1e-12);
}

// Opposite Y currents (no net force) tilt the beam until the joints' torque k_phi phi equals the
// motors' D cos(phi) k_m (i_Y1 - i_Y2) (tau(q)'s phi row); without joints the beam keeps turning.
TEST(Tilt4, UnequalYForcesTiltTheBeamAgainstTheJoints) {
  double omega = 0.0;
  const Tilt4Params p = jointed(0.7, omega);
  const auto f = [&p](const Tilt4State& x, const Vec3& u) { return tilt4_derivative(p, x, u); };
  Tilt4State x = Tilt4State::Zero();
  x(2) = p.D;
  const Vec3 u{0.1, -0.1, 0.0};
  for (int k = 0; k < 20000; ++k) x = rk4_step(f, x, u, 1e-4);  // 2 s: e^{-0.7 omega 2} = e^-176
  const double torque = (tilt4_input_matrix(p, x.head<4>()) * u)(1);
  EXPECT_NEAR(p.joint_stiffness * x(1), torque, 1e-9 * std::abs(torque));
  EXPECT_NEAR(x(1), p.D * p.k_m * (u(0) - u(1)) / p.joint_stiffness, 1e-6 * std::abs(x(1)));
  EXPECT_NEAR(x(5), 0.0, 1e-12);
  Tilt4Params free = p;
  free.joint_stiffness = free.joint_damping = 0.0;
  Tilt4State y = Tilt4State::Zero();
  y(2) = p.D;
  for (int k = 0; k < 20000; ++k) y = rk4_step([&free](const Tilt4State& s, const Vec3& v) { return tilt4_derivative(free, s, v); }, y, u, 1e-4);
  EXPECT_GT(std::abs(y(1)), 100.0 * std::abs(x(1)));
}

// With the default (zero) joints tilt4 is Appendix B's model bit for bit.
TEST(Tilt4, NoJointsIsAppendixBBitForBit) {
  Rng rng(5);
  Tilt4Params p = asymmetric_params(), zero = p;
  zero.joint_stiffness = 0.0;
  zero.joint_damping = 0.0;
  for (int n = 0; n < 100; ++n) {
    Tilt4State x;
    x << random_q(rng, p), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-5, 5);
    const Vec3 u{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
    Tilt4Params stiff = p;
    stiff.joint_stiffness = 1e4;
    EXPECT_EQ(tilt4_derivative(p, x, u), tilt4_derivative(zero, x, u));
    EXPECT_NE(tilt4_derivative(stiff, x, u), tilt4_derivative(p, x, u));
  }
}

}  // namespace
}  // namespace hdrive
