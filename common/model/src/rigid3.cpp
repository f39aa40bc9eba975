#include "hdrive/model/rigid3.h"

#include <cmath>

namespace hdrive {
namespace {

// M and rhs from one sin/cos of theta: the same values as the public functions give.
Mat3 mass_matrix(const Rigid3Params& p, double s, double c) {
  const double ml = p.m_3 * p.l;
  Mat3 m;
  m << p.m_x, 0.0, -0.5 * ml * s,  //
      0.0, p.m_y, ml * c,          //
      -ml * s, ml * c, p.I;
  return m;
}

Vec3 rhs(const Rigid3Params& p, double s, double c, double theta_dot, const Vec2& u) {
  const double ml = p.m_3 * p.l;
  const double w2 = theta_dot * theta_dot;
  return Vec3{p.k_m * u(0) + 0.5 * ml * c * w2,  //
              -p.k_m * u(1) + ml * s * w2,       //
              -p.friction.torque(theta_dot)};
}

// q'' = M^-1 b for (3.2)'s M without forming it. Rows 1 and 2 give r_x'' and r_y'' in terms of
// theta''; putting them into row 3 leaves theta'' times the Schur complement of M's diagonal
// block diag(m_x, m_y),
//   schur = I - (m3 l)^2 sin^2(th) / (2 m_x) - (m3 l)^2 cos^2(th) / m_y   (det M = m_x m_y schur).
// No pivoting is needed: M = diag(1/2, 1, 1) S with S = [[2 m_x, 0, -m3 l s], [0, m_y, m3 l c],
// [-m3 l s, m3 l c, I]] symmetric (the Y-moving mass is 2 m_x, (3.3)), positive definite exactly
// when schur > 0 (Table 4.1: schur >= 0.995 I at every theta; common/params refuses sets with
// det M near 0), and elimination without pivoting is backward stable for it, |L||U| = |M|.
// These are Eigen's partialPivLu().solve() operations in its order whenever it swaps no rows,
// i.e. m3 l |sin th| <= m_x and m3 l |cos th| <= m_y (kg m against tens of kg for the H-drive),
// so the same bits (tests/model/test_rigid3_solve.cpp); only its products with M's zeros are left
// out, which could change no more than the sign of a zero acceleration.
Vec3 solve(const Rigid3Params& p, double s, double c, const Vec3& b) {
  const double ml = p.m_3 * p.l;
  const double m02 = -0.5 * ml * s;  // M(0,2)
  const double m20 = -ml * s;        // M(2,0)
  const double m21 = ml * c;         // M(2,1) = M(1,2)
  const double l20 = m20 / p.m_x, l21 = m21 / p.m_y;
  const double schur = (p.I - l20 * m02) - l21 * m21;
  const double theta_dd = (b(2) - (l20 * b(0) + l21 * b(1))) / schur;
  return Vec3{(b(0) - m02 * theta_dd) / p.m_x, (b(1) - m21 * theta_dd) / p.m_y, theta_dd};
}

}  // namespace

Mat3 rigid3_mass_matrix(const Rigid3Params& p, double theta) { return mass_matrix(p, std::sin(theta), std::cos(theta)); }

Vec3 rigid3_rhs(const Rigid3Params& p, double theta, double theta_dot, const Vec2& u) {
  return rhs(p, std::sin(theta), std::cos(theta), theta_dot, u);
}

namespace {

// x' = (q', q'') with one sin/cos of theta, inlined into both derivative overloads (the plant's
// RK4 stages): the extra torque, when there is one, is added to row 3's rhs (none: no addition,
// whose + 0 could flip the sign of a zero).
template <bool kTorque>
Rigid3State derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double tau) {
  const double s = std::sin(x(2)), c = std::cos(x(2));
  Vec3 b = rhs(p, s, c, x(5), u);
  if constexpr (kTorque) b(2) += tau;
  Rigid3State dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = solve(p, s, c, b);
  return dx;
}

}  // namespace

Vec3 rigid3_accel(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  const double s = std::sin(x(2)), c = std::cos(x(2));
  return solve(p, s, c, rhs(p, s, c, x(5), u));
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  return derivative<false>(p, x, u, 0.0);
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double tau) {
  return derivative<true>(p, x, u, tau);
}

}  // namespace hdrive
