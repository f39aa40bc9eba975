// solve_partial_pivot gives Eigen's PartialPivLU<Mat3>::solve bit for bit: on rigid3's mass
// matrices over the whole circle and perturbed parameters, on random matrices of every pivot
// order, on ties between pivot candidates and on singular ones.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <bit>
#include <cstdint>
#include <random>

#include "hdrive/model/lu3.h"
#include "hdrive/model/rigid3.h"

namespace hdrive {
namespace {

void expect_same_bits(const Mat3& m, const Vec3& b) {
  const Vec3 eigen = m.partialPivLu().solve(b);
  const Vec3 ours = solve_partial_pivot(m, b);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ours(i)), std::bit_cast<std::uint64_t>(eigen(i)))
        << "x(" << i << ") = " << ours(i) << " vs Eigen " << eigen(i) << "\nM =\n" << m << "\nb = " << b.transpose();
  }
}

TEST(SolvePartialPivot, EqualsEigenOnRigid3MassMatrices) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-10.0, 10.0), scale(0.5, 2.0), value(-100.0, 100.0);
  for (int n = 0; n < 200000; ++n) {
    Rigid3Params p;
    if (n % 2 == 1) {  // studies perturb the plant; a heavy long link moves the pivots
      p.m_x *= scale(rng);
      p.m_3 *= scale(rng) * (n % 4 == 1 ? 1.0 : 500.0);
      p.l *= scale(rng);
      p.I *= scale(rng);
    }
    expect_same_bits(rigid3_mass_matrix(p, angle(rng)), Vec3{value(rng), value(rng), value(rng)});
  }
}

TEST(SolvePartialPivot, EqualsEigenOnRandomTiedAndSingularMatrices) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> small(-2, 2);
  for (int n = 0; n < 200000; ++n) {
    Mat3 m;
    Vec3 b;
    // Small integers give ties of |pivot candidates|, zero pivots and singular matrices.
    const bool ties = n % 3 == 0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m(i, j) = ties ? small(rng) : value(rng);
      b(i) = value(rng);
    }
    expect_same_bits(m, b);
  }
}

}  // namespace
}  // namespace hdrive
