#include "hdrive/model/rigid3.h"

#include <Eigen/LU>
#include <cmath>

namespace hdrive {

Mat3 rigid3_mass_matrix(const Rigid3Params& p, double theta) {
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double ml = p.m_3 * p.l;
  Mat3 m;
  m << p.m_x, 0.0, -0.5 * ml * s,  //
      0.0, p.m_y, ml * c,          //
      -ml * s, ml * c, p.I;
  return m;
}

Vec3 rigid3_rhs(const Rigid3Params& p, double theta, double theta_dot, const Vec2& u) {
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double ml = p.m_3 * p.l;
  const double w2 = theta_dot * theta_dot;
  return Vec3{p.k_m * u(0) + 0.5 * ml * c * w2,  //
              -p.k_m * u(1) + ml * s * w2,       //
              -p.friction.torque(theta_dot)};
}

Vec3 rigid3_accel(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  return rigid3_mass_matrix(p, x(2)).partialPivLu().solve(rigid3_rhs(p, x(2), x(5), u));
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u) {
  Rigid3State dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = rigid3_accel(p, x, u);
  return dx;
}

Rigid3State rigid3_derivative(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double tau) {
  Vec3 rhs = rigid3_rhs(p, x(2), x(5), u);
  rhs(2) += tau;
  Rigid3State dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = rigid3_mass_matrix(p, x(2)).partialPivLu().solve(rhs);
  return dx;
}

}  // namespace hdrive
