// Link bearing friction of (3.2): tau_f = c_s (2/pi) arctan(varphi * theta_dot) + c_v * theta_dot.
// A smooth Coulomb approximation plus viscous friction; it has no stiction (the report blames
// that for the simulated link moving more than the real one).
#pragma once

#include <numbers>
#include <cmath>

namespace hdrive {

struct BearingFriction {
  double c_s = 0.0;     ///< Coulomb level [N m]
  double c_v = 0.0;     ///< viscous coefficient [N m s/rad]
  double varphi = 0.0;  ///< arctan sharpness [s/rad]

  /// Friction torque opposing the link rate [N m] (positive for positive theta_dot).
  [[nodiscard]] double torque(double theta_dot) const {
    return c_s * (2.0 / std::numbers::pi) * std::atan(varphi * theta_dot) + c_v * theta_dot;
  }
  /// d torque / d theta_dot, used by the linearisations (3.15).
  [[nodiscard]] double slope(double theta_dot) const {
    const double a = varphi * theta_dot;
    return c_s * (2.0 / std::numbers::pi) * varphi / (1.0 + a * a) + c_v;
  }
};

}  // namespace hdrive
