// Tracking and zero dynamics of the link (link_dynamics.h).
#include "hdrive/model/analysis/link_dynamics.h"

#include <cmath>

namespace hdrive {

Vec2 tracking_dynamics(const Rigid3Params& p, const Vec2& z, const Vec2& a) {
  const double ml = p.m_3 * p.l;
  const double torque = ml * std::sin(z(0)) * a(0) - ml * std::cos(z(0)) * a(1) - p.friction.torque(z(1));
  return Vec2{z(1), torque / p.I};
}

Mat2 tracking_linearisation(const Rigid3Params& p, const Vec2& a, const Vec2& z0) {
  const double ml = p.m_3 * p.l;
  Mat2 A;
  A << 0.0, 1.0,  //
      ml * (a(0) * std::cos(z0(0)) + a(1) * std::sin(z0(0))) / p.I, -p.friction.slope(z0(1)) / p.I;
  return A;
}

Eigen::Matrix<std::complex<double>, 2, 1> eigenvalues2(const Mat2& A) {
  return Eigen::EigenSolver<Mat2>(A, false).eigenvalues();
}

Vec2 zero_dynamics(const Rigid3Params& p, const Vec2& z) { return tracking_dynamics(p, z, Vec2::Zero()); }

}  // namespace hdrive
