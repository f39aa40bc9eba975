// Relative degree and decoupling matrix of rigid3 (3.2) with outputs y = (r_x, r_y), (3.6)-(3.8).
//
// y_i = x_i and x_i' = x_{i+3} (3.5): y_i' does not depend on u (L_g h_i = 0, (3.7)), and
// y'' = (r_x'', r_y'') = L_f^2 h(x) + E(theta) u with the decoupling matrix E = d(r'')/du, the
// first two rows of M(theta)^-1 [k_m 0; 0 -k_m; 0 0] from (3.2). The relative degree is {2, 2}
// where E is regular.
#pragma once

#include <array>

#include "hdrive/model/analysis/linearisation.h"
#include "hdrive/model/rigid3.h"

namespace hdrive {

/// E(theta) = d(r_x'', r_y'')/d(i_Y, i_X) [m/(s^2 A)].
[[nodiscard]] Mat2 rigid3_decoupling_matrix(const Rigid3Params& p, double theta);

/// Drift part L_f^2 h(x) = (r_x'', r_y'') at u = 0 [m/s^2].
[[nodiscard]] Vec2 rigid3_output_drift(const Rigid3Params& p, const Rigid3State& x);

/// Relative degree of each output y_i = x_i for i < N/2 of a mechanical system (x = (q, q')),
/// read off its linearisation at a state: 1 if row i of B is nonzero, 2 if row i + N/2 is,
/// otherwise 0 (meaning "more than 2 / undefined here"). abs_tol is the zero threshold on |B_ij|.
template <int N, int M, int P>
[[nodiscard]] std::array<int, P> relative_degree(const Eigen::Matrix<double, N, M>& B, double abs_tol) {
  std::array<int, P> r{};
  for (int i = 0; i < P; ++i) {
    if (B.row(i).cwiseAbs().maxCoeff() > abs_tol) {
      r[i] = 1;
    } else if (B.row(i + N / 2).cwiseAbs().maxCoeff() > abs_tol) {
      r[i] = 2;
    }
  }
  return r;
}

/// Relative degree of (r_x, r_y) for rigid3 at x (expected {2, 2} everywhere).
[[nodiscard]] std::array<int, 2> rigid3_relative_degree(const Rigid3Params& p, const Rigid3State& x);

}  // namespace hdrive
