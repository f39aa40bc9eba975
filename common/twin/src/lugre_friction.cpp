#include "hdrive/twin/lugre_friction.h"

#include <cmath>

namespace hdrive::twin {

double LuGreParams::level(double v) const {
  if (!(stribeck_velocity > 0.0)) return coulomb;
  const double r = v / stribeck_velocity;
  return coulomb + (stiction - coulomb) * std::exp(-r * r);
}

double LuGreParams::steady_state(double v) const {
  const double sgn = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return level(v) * sgn + sigma2 * v;
}

double LuGreFriction::step(double v, double h) {
  const double z0 = z_;
  if (v != 0.0) {
    const double a = p_.sigma0 * std::abs(v) / p_.level(v);
    const double z_ss = v / a;
    z_ = z_ss + (z0 - z_ss) * std::exp(-a * h);
  }
  const double z_dot = (z_ - z0) / h;
  return p_.sigma0 * z_ + p_.sigma1 * z_dot + p_.sigma2 * v;
}

}  // namespace hdrive::twin
