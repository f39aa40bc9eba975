// Linearisation, controllability (B.14)-(B.15), decoupling matrix and relative degree of (3.2).
#include "hdrive/model/analysis/linearisation.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "hdrive/model/analysis/controllability.h"
#include "hdrive/model/analysis/decoupling.h"
#include "random_state.h"

namespace hdrive {
namespace {

using test::Rng;

TEST(Linearise, ExactOnLinearSystem) {
  Rng rng(31);
  const Mat4 A = Eigen::Matrix<double, 4, 4>::NullaryExpr([&](Eigen::Index, Eigen::Index) { return rng.uniform(-3, 3); });
  Eigen::Matrix<double, 4, 2> B;
  B << 1, 2, 3, 4, 5, 6, 7, 8;
  const auto f = [&](const Vec4& x, const Vec2& u) -> Vec4 { return A * x + B * u; };
  const auto lin = linearise(f, rng.vec<4>(-5, 5), rng.vec<2>(-5, 5));
  EXPECT_LT((lin.A - A).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((lin.B - B).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Linearise, QuadraticTermsAreDifferentiated) {
  // f = (x0^2 u0, sin x1): A = [2 x0 u0, 0; 0, cos x1], B = [x0^2; 0].
  const auto f = [](const Vec2& x, const Eigen::Matrix<double, 1, 1>& u) -> Vec2 {
    return Vec2{x(0) * x(0) * u(0), std::sin(x(1))};
  };
  const Vec2 x0{1.3, 0.4};
  const Eigen::Matrix<double, 1, 1> u0{-0.8};
  const auto lin = linearise(f, x0, u0);
  EXPECT_NEAR(lin.A(0, 0), 2 * 1.3 * -0.8, 1e-9);
  EXPECT_NEAR(lin.A(1, 1), std::cos(0.4), 1e-9);
  EXPECT_NEAR(lin.B(0, 0), 1.3 * 1.3, 1e-9);
}

TEST(Controllability, Tilt4AtRestReproducesB15) {
  const Tilt4Params p;
  Tilt4State x0 = Tilt4State::Zero();
  x0(2) = p.D;
  const auto lin = tilt4_linearisation(p, x0, Vec3::Zero());
  const auto P = controllability_matrix(lin.A, lin.B);
  EXPECT_EQ(numerical_rank(P), 6);
  // (B.15) nonzero entries, states (q, q'), columns (B, AB, ...).
  Eigen::Matrix<double, 8, 24> expected = Eigen::Matrix<double, 8, 24>::Zero();
  for (int block = 0; block < 2; ++block) {
    const int row = block == 0 ? 4 : 0;  // B fills the velocity rows, AB the position rows
    const int col = 3 * block;
    expected(row + 0, col + 0) = 1.25;
    expected(row + 0, col + 1) = 1.25;
    expected(row + 1, col + 0) = 8.57;
    expected(row + 1, col + 1) = -8.57;
    expected(row + 2, col + 2) = 8.14;
    expected(row + 3, col + 2) = -28.73;
  }
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 24; ++j) {
      EXPECT_NEAR(P(i, j), expected(i, j), 0.006) << "P(" << i << ", " << j << ")";
    }
  }
}

TEST(Controllability, Rigid3AtRestIsNotControllable) {
  // At rest (theta0, 0) with u = 0, the third row of (3.2) linearised with friction slope c gives
  // I th'' - m3 l s0 r_x'' + m3 l c0 r_y'' = -c th', so w = (0, 0, c, -m3 l s0, m3 l c0, I) is
  // conserved (w^T A = 0, w^T B = 0): rank 5. Without friction theta' and its integral
  // both decouple: w1 = (0, 0, 0, -m3 l s0, m3 l c0, I), w2 = (-m3 l s0, m3 l c0, I, 0, 0, 0): rank 4.
  Rng rng(32);
  for (int k = 0; k < 10; ++k) {
    const double th = rng.uniform(0.0, 2 * M_PI);
    Rigid3State x0 = Rigid3State::Zero();
    x0(2) = th;
    Rigid3Params p;
    const double ml = p.m_3 * p.l;
    const auto lin = rigid3_linearisation(p, x0, Vec2::Zero());
    const auto P = controllability_matrix(lin.A, lin.B);
    EXPECT_EQ(numerical_rank(P), 5) << "theta0 = " << th;
    Vec6 w;
    w << 0, 0, p.friction.slope(0.0), -ml * std::sin(th), ml * std::cos(th), p.I;
    EXPECT_LT((w.transpose() * P).cwiseAbs().maxCoeff(), 1e-8 * P.cwiseAbs().maxCoeff());

    p.friction = BearingFriction{};
    const auto lin0 = rigid3_linearisation(p, x0, Vec2::Zero());
    const auto P0 = controllability_matrix(lin0.A, lin0.B);
    EXPECT_EQ(numerical_rank(P0), 4);
    Vec6 w2;
    w2 << -ml * std::sin(th), ml * std::cos(th), p.I, 0, 0, 0;
    EXPECT_LT((w2.transpose() * P0).cwiseAbs().maxCoeff(), 1e-8 * P0.cwiseAbs().maxCoeff());
  }
}

TEST(Controllability, RankOfKnownMatrices) {
  Eigen::Matrix<double, 3, 3> m;
  m << 1, 2, 3, 2, 4, 6, 0, 0, 1;
  EXPECT_EQ(numerical_rank(m), 2);
  EXPECT_EQ(numerical_rank(Eigen::Matrix<double, 3, 3>::Identity().eval()), 3);
  EXPECT_EQ(numerical_rank(Eigen::Matrix<double, 3, 3>::Zero().eval()), 0);
}

/// Hand-derived: eliminating theta'' = m3 l (s r_x'' - c r_y'')/I from rows 1-2 of (3.2) gives
/// N r'' = diag(k_m, -k_m) u with N = [m_x - a s^2/2, a s c/2; a s c, m_y - a c^2], a = (m3 l)^2/I.
Mat2 closed_form_decoupling(const Rigid3Params& p, double th) {
  const double a = p.m_3 * p.l * p.m_3 * p.l / p.I;
  const double s = std::sin(th), c = std::cos(th);
  Mat2 n;
  n << p.m_x - 0.5 * a * s * s, 0.5 * a * s * c, a * s * c, p.m_y - a * c * c;
  Mat2 k;
  k << p.k_m, 0, 0, -p.k_m;
  return n.inverse() * k;
}

TEST(Decoupling, MatchesClosedFormAndIsRegular) {
  Rng rng(33);
  const Rigid3Params p;
  for (int k = 0; k < 200; ++k) {
    const double th = rng.uniform(-10.0, 10.0);
    const Mat2 E = rigid3_decoupling_matrix(p, th);
    const Mat2 ref = closed_form_decoupling(p, th);
    EXPECT_LT((E - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
    EXPECT_GT(std::abs(E.determinant()), 1e-3 * std::abs(ref(0, 0) * ref(1, 1)));
    // d(r'')/du of the full model at a random state equals E (r'' is affine in u).
    Rigid3State x;
    x << rng.vec<3>(-0.3, 0.3), rng.vec<3>(-2, 2);
    x(2) = th;
    const Vec2 u = rng.vec<2>(-2, 2);
    const Vec2 du{0.1, 0.0}, dv{0.0, 0.1};
    const Vec3 a0 = rigid3_accel(p, x, u);
    EXPECT_LT(((rigid3_accel(p, x, u + du) - a0).head<2>() / 0.1 - E.col(0)).norm(), 1e-9);
    EXPECT_LT(((rigid3_accel(p, x, u + dv) - a0).head<2>() / 0.1 - E.col(1)).norm(), 1e-9);
    EXPECT_LT((rigid3_output_drift(p, x) + E * u - a0.head<2>()).norm(), 1e-9);
  }
}

TEST(Decoupling, RelativeDegreeIsTwoTwo) {
  Rng rng(34);
  const Rigid3Params p;
  for (int k = 0; k < 50; ++k) {
    Rigid3State x;
    x << rng.vec<3>(-0.3, 0.3), rng.vec<3>(-5, 5);
    x(2) = rng.uniform(-7.0, 7.0);
    const auto r = rigid3_relative_degree(p, x);
    EXPECT_EQ(r[0], 2);
    EXPECT_EQ(r[1], 2);
  }
  // Includes the angles where one input drops out of one output (pi/2: i_X not in r_x'').
  for (double th : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
    Rigid3State x = Rigid3State::Zero();
    x(2) = th;
    const auto r = rigid3_relative_degree(p, x);
    EXPECT_EQ(r[0], 2);
    EXPECT_EQ(r[1], 2);
  }
}

}  // namespace
}  // namespace hdrive
