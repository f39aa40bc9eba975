// Tracking dynamics (3.14), their linearisation (3.15) and the zero dynamics (3.16) of rigid3.
//
// With the outputs tracking exactly (r_x'' = a_x, r_y'' = a_y), the third row of (3.2) leaves
//   theta'' = (m_3 l sin(theta) a_x - m_3 l cos(theta) a_y - tau_f(theta')) / I        (3.14)
// with z_5 = theta, z_6 = theta'. Linearised about (theta0, theta0') for constant (a_x, a_y):
//   A = [0, 1; m_3 l (a_x cos(theta0) + a_y sin(theta0)) / I, -tau_f'(theta0') / I]
// which at theta0 = theta0' = 0 is (3.15): A21 = m_3 l a_x / I, A22 = -(c_v + c_s (2/pi) varphi)/I.
// (The a_y term contributes a_y sin(theta0) to A21 away from theta0 = 0; (3.15) drops it because
// the report linearises at theta0 = 0 with a_y = 0.) Zero dynamics (3.16): a_x = a_y = 0.
#pragma once

#include <Eigen/Eigenvalues>
#include <complex>

#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// (theta', theta'') of (3.14) at z = (theta, theta') [rad, rad/s] for a = (a_x, a_y) [m/s^2].
[[nodiscard]] Vec2 tracking_dynamics(const Rigid3Params& p, const Vec2& z, const Vec2& a);

/// Jacobian of (3.14) with respect to z at z0 for constant a; (3.15) at z0 = 0.
[[nodiscard]] Mat2 tracking_linearisation(const Rigid3Params& p, const Vec2& a, const Vec2& z0 = Vec2::Zero());

/// Eigenvalues of a real 2x2 matrix [1/s].
[[nodiscard]] Eigen::Matrix<std::complex<double>, 2, 1> eigenvalues2(const Mat2& A);

/// Zero dynamics (3.16): (theta', -tau_f(theta')/I).
[[nodiscard]] Vec2 zero_dynamics(const Rigid3Params& p, const Vec2& z);

}  // namespace hdrive
