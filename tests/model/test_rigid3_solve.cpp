// rigid3's closed-form solve of (3.2) (rigid3.cpp): Eigen's partialPivLu().solve() of the same M
// and rhs bit for bit wherever Eigen swaps no rows (m3 l |sin th| <= m_x, m3 l |cos th| <= m_y:
// every physical parameter set), and M q'' = rhs to rounding (Gaussian elimination's backward
// error bound) for every positive-definite parameter set, including heavy links where Eigen pivots.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hdrive/model/rigid3.h"
#include "random_state.h"

namespace hdrive {
namespace {

// Table 4.1 scaled by [0.5, 2] each; `link` scales m_3 further (a heavy link).
Rigid3Params perturbed(test::Rng& rng, double link) {
  Rigid3Params p;
  p.m_x *= rng.uniform(0.5, 2.0);
  p.m_y *= rng.uniform(0.5, 2.0);
  p.m_3 *= rng.uniform(0.5, 2.0) * link;
  p.l *= rng.uniform(0.5, 2.0);
  p.I *= rng.uniform(0.5, 2.0);
  return p;
}

Rigid3State random_state(test::Rng& rng) {
  Rigid3State x = rng.vec<6>(-1.0, 1.0);
  x(2) = rng.uniform(-10.0, 10.0);  // the whole circle, several turns
  x(5) = rng.uniform(-50.0, 50.0);  // through the friction's arctan and the w^2 terms
  return x;
}

bool swaps_rows(const Rigid3Params& p, double theta) {
  const double ml = p.m_3 * p.l;
  return std::abs(ml * std::sin(theta)) > p.m_x || std::abs(ml * std::cos(theta)) > p.m_y;
}

// S = diag(2, 1, 1) M is positive definite iff the Schur complement of diag(2 m_x, m_y) is > 0.
bool positive_definite(const Rigid3Params& p, double theta) {
  const double ml = p.m_3 * p.l, s = std::sin(theta), c = std::cos(theta);
  return p.I - ml * ml * (s * s / (2.0 * p.m_x) + c * c / p.m_y) > 0.0;
}

TEST(Rigid3Solve, EqualsEigenPartialPivLuBitForBitWithoutRowSwaps) {
  test::Rng rng(3);
  int heavy_compared = 0;
  for (int n = 0; n < 200000; ++n) {
    // Table 4.1 itself, perturbed sets, and links up to 1000x heavier (those Eigen would pivot for are skipped).
    const Rigid3Params p = n % 3 == 0 ? Rigid3Params{} : perturbed(rng, n % 3 == 1 ? 1.0 : 1000.0);
    const Rigid3State x = random_state(rng);
    const Vec2 u = rng.vec<2>(-5.0, 5.0);
    if (n % 3 != 2) {
      ASSERT_FALSE(swaps_rows(p, x(2)));  // Table 4.1 and its perturbations never pivot
    } else if (swaps_rows(p, x(2))) {
      continue;
    } else {
      ++heavy_compared;
    }
    const Vec3 eigen = rigid3_mass_matrix(p, x(2)).partialPivLu().solve(rigid3_rhs(p, x(2), x(5), u));
    const Vec3 ours = rigid3_accel(p, x, u);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(ours(i)), std::bit_cast<std::uint64_t>(eigen(i)))
          << "q''(" << i << ") = " << ours(i) << " vs Eigen " << eigen(i) << " at x = " << x.transpose();
    }
    // The torque overload solves the same system with tau added to row 3's rhs.
    Vec3 b = rigid3_rhs(p, x(2), x(5), u);
    b(2) += 0.01;
    const Vec3 eigen_tau = rigid3_mass_matrix(p, x(2)).partialPivLu().solve(b);
    const Vec3 ours_tau = rigid3_derivative(p, x, u, 0.01).tail<3>();
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(ours_tau(i)), std::bit_cast<std::uint64_t>(eigen_tau(i))) << i;
    }
  }
  EXPECT_GT(heavy_compared, 0);
}

// Higham, Accuracy and Stability of Numerical Algorithms, Thm 9.4: LU without pivoting of an
// n x n matrix gives x with |b - M x| <= gamma_3n |L||U| |x|, gamma_k = k u / (1 - k u). For this
// M, positive-definite S, |L||U| = |M| (row 3 of |L||U| is |m20|, |m21|, l20 m02 + l21 m21 +
// schur = I, all terms >= 0). The residual is computed in long double (64-bit mantissa), whose
// own rounding is below 1 % of the bound here, so the test allows gamma_9 * 1.01.
TEST(Rigid3Solve, SatisfiesMassMatrixEquationToRounding) {
  test::Rng rng(4);
  constexpr double u = std::numeric_limits<double>::epsilon() / 2.0;
  constexpr double gamma9 = 9.0 * u / (1.0 - 9.0 * u);
  int heavy_swapping = 0;
  for (int n = 0; n < 200000; ++n) {
    // Heavy links up to 1e4 x Table 4.1's m_3 with I raised enough for S to stay positive
    // definite: Eigen would pivot there, the closed form does not need to.
    Rigid3Params p = perturbed(rng, n % 2 == 0 ? 1.0 : 1e4);
    const Rigid3State x = random_state(rng);
    const Vec2 u_in = rng.vec<2>(-5.0, 5.0);
    if (n % 2 == 1) {
      const double ml = p.m_3 * p.l;
      p.I = ml * ml * (1.0 / (2.0 * p.m_x) + 1.0 / p.m_y) * rng.uniform(1.01, 4.0);
    }
    ASSERT_TRUE(positive_definite(p, x(2)));
    if (swaps_rows(p, x(2))) ++heavy_swapping;
    const Mat3 M = rigid3_mass_matrix(p, x(2));
    const Vec3 b = rigid3_rhs(p, x(2), x(5), u_in);
    const Vec3 q = rigid3_accel(p, x, u_in);
    for (int i = 0; i < 3; ++i) {
      long double r = b(i), bound = 0.0L;
      for (int j = 0; j < 3; ++j) {
        r -= static_cast<long double>(M(i, j)) * q(j);
        bound += std::abs(static_cast<long double>(M(i, j)) * q(j));
      }
      ASSERT_LE(std::abs(r), 1.01L * gamma9 * bound) << "row " << i << " at x = " << x.transpose() << "\nM =\n" << M;
    }
  }
  EXPECT_GT(heavy_swapping, 0);  // the case where Eigen's LU pivots is exercised
}

}  // namespace
}  // namespace hdrive
