#include "hdrive/twin/flexible_modes.h"

#include <cmath>
#include <numbers>

namespace hdrive::twin {

ModeFilter::ModeFilter(double frequency, double damping, double h) {
  // A = [0 1; -w^2 -2 zeta w], B = (0, 1). Underdamped: e^{At} in closed form.
  const double w = 2.0 * std::numbers::pi * frequency;
  const double wd = w * std::sqrt(1.0 - damping * damping);
  const double e = std::exp(-damping * w * h);
  const double c = std::cos(wd * h);
  const double s = std::sin(wd * h);
  const double k = damping * w / wd;
  phi_ << e * (c + k * s), e * s / wd,  //
      -e * w * w / wd * s, e * (c - k * s);
  // Gamma = A^-1 (Phi - I) B with A^-1 = [-2 zeta / w, -1 / w^2; 1, 0].
  gamma_ << -2.0 * damping / w * phi_(0, 1) - (phi_(1, 1) - 1.0) / (w * w), phi_(0, 1);
}

}  // namespace hdrive::twin
