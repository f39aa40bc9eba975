// Decoupling matrix and relative degree of rigid3 (decoupling.h).
#include "hdrive/model/analysis/decoupling.h"

#include <Eigen/LU>

namespace hdrive {

Mat2 rigid3_decoupling_matrix(const Rigid3Params& p, double theta) {
  Eigen::Matrix<double, 3, 2> input = Eigen::Matrix<double, 3, 2>::Zero();
  input(0, 0) = p.k_m;   // k_m i_Y in row 1 of (3.2)
  input(1, 1) = -p.k_m;  // -k_m i_X in row 2
  const Eigen::Matrix<double, 3, 2> accel = rigid3_mass_matrix(p, theta).partialPivLu().solve(input);
  return accel.topRows<2>();
}

Vec2 rigid3_output_drift(const Rigid3Params& p, const Rigid3State& x) {
  return rigid3_accel(p, x, Vec2::Zero()).head<2>();
}

std::array<int, 2> rigid3_relative_degree(const Rigid3Params& p, const Rigid3State& x) {
  const Linearisation<6, 2> lin = rigid3_linearisation(p, x, Vec2::Zero());
  // The B entries are rational functions of theta evaluated exactly up to rounding (f is affine
  // in u), so 1e-9 of the largest entry separates structural zeros from couplings.
  return relative_degree<6, 2, 2>(lin.B, 1e-9 * lin.B.cwiseAbs().maxCoeff());
}

}  // namespace hdrive
