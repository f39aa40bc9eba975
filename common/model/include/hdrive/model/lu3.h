// x = M^-1 b for a 3x3 M, computed exactly as Eigen 3.4's M.partialPivLu().solve(b) computes it
// (the same pivots, the same floating-point operations in the same order), without its
// generic-size loops and the norm and determinant sign it also computes: a plant evaluates it
// four times a step, and the simulator's logs must not change by a bit (tests/model/test_lu3.cpp
// compares it with Eigen bit for bit).
#pragma once

#include <cmath>
#include <utility>

#include "hdrive/model/types.h"

namespace hdrive {

[[nodiscard]] inline Vec3 solve_partial_pivot(const Mat3& m, const Vec3& rhs) {
  double a[3][3] = {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
  double b[3] = {rhs(0), rhs(1), rhs(2)};
  // Eigen's unblocked_lu for a fixed 3x3: columns 0 and 1 (the last entry needs no step). The
  // pivot is the first row with the largest |a(i,k)|; a zero pivot leaves its column undivided.
  for (int k = 0; k < 2; ++k) {
    int p = k;
    double biggest = std::abs(a[k][k]);
    for (int i = k + 1; i < 3; ++i) {
      if (std::abs(a[i][k]) > biggest) {
        biggest = std::abs(a[i][k]);
        p = i;
      }
    }
    if (biggest != 0.0) {
      if (p != k) {
        for (int j = 0; j < 3; ++j) std::swap(a[k][j], a[p][j]);
      }
      for (int i = k + 1; i < 3; ++i) a[i][k] /= a[k][k];
    }
    // The rows swap in b as P b (the transpositions applied in order).
    std::swap(b[k], b[p]);
    for (int j = k + 1; j < 3; ++j) {
      for (int i = k + 1; i < 3; ++i) a[i][j] -= a[i][k] * a[k][j];
    }
  }
  // Unit-lower then upper triangular solves, unrolled as Eigen does for a fixed-size vector:
  // row-wise dot products, the two-term one summed left to right.
  b[1] -= a[1][0] * b[0];
  b[2] -= a[2][0] * b[0] + a[2][1] * b[1];
  b[2] /= a[2][2];
  b[1] -= a[1][2] * b[2];
  b[1] /= a[1][1];
  b[0] -= a[0][1] * b[1] + a[0][2] * b[2];
  b[0] /= a[0][0];
  return Vec3{b[0], b[1], b[2]};
}

}  // namespace hdrive
