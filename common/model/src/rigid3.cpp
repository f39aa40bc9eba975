#include "hdrive/model/rigid3.h"

#include <cmath>

#include "hdrive/model/lu3.h"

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

}  // namespace

Mat3 rigid3_mass_matrix(const Rigid3Params& p, double theta) { return mass_matrix(p, std::sin(theta), std::cos(theta)); }

Vec3 rigid3_rhs(const Rigid3Params& p, double theta, double theta_dot, const Vec2& u) {
  return rhs(p, std::sin(theta), std::cos(theta), theta_dot, u);
}

Vec3 rigid3_accel(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  const double s = std::sin(x(2)), c = std::cos(x(2));
  return solve_partial_pivot(mass_matrix(p, s, c), rhs(p, s, c, x(5), u));
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  Rigid3State dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = rigid3_accel(p, x, u);
  return dx;
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double tau) {
  const double s = std::sin(x(2)), c = std::cos(x(2));
  Vec3 b = rhs(p, s, c, x(5), u);
  b(2) += tau;
  Rigid3State dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = solve_partial_pivot(mass_matrix(p, s, c), b);
  return dx;
}

}  // namespace hdrive
