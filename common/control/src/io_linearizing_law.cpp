#include "hdrive/control/io_linearizing_law.h"

#include <cmath>

namespace hdrive {

namespace {

// s, c: sin and cos of x(2), computed once by the caller.
double link_acceleration(const Rigid3Params& p, double s, double c, const Rigid3State& x, const Vec2& nu) {
  const double ml = p.m_3 * p.l;
  return (ml * s * nu(0) - ml * c * nu(1) - p.friction.torque(x(5))) / p.I;
}

}  // namespace

double io_link_acceleration(const Rigid3Params& p, const Rigid3State& x, const Vec2& nu) {
  return link_acceleration(p, std::sin(x(2)), std::cos(x(2)), x, nu);
}

IoLawForces io_linearizing_forces(const Rigid3Params& p, const Rigid3State& x, const Vec2& nu) {
  const double s = std::sin(x(2));
  const double c = std::cos(x(2));
  const double ml = p.m_3 * p.l;
  const double w2 = x(5) * x(5);
  const double th_dd = link_acceleration(p, s, c, x, nu);
  IoLawForces f;
  f.feed_forward = Vec2{p.m_x * nu(0), -p.m_y * nu(1)};
  f.normal = Vec2{-0.5 * ml * c * w2, ml * s * w2};
  f.tangential = Vec2{-0.5 * ml * s * th_dd, -ml * c * th_dd};
  return f;
}

Vec2 io_linearizing_currents(const Rigid3Params& p, const Rigid3State& x, const Vec2& nu) {
  const IoLawForces f = io_linearizing_forces(p, x, nu);
  return (f.feed_forward + f.normal + f.tangential) / p.k_m;
}

}  // namespace hdrive
