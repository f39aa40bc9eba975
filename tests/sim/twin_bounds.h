// Shared by the twin's closed-loop tests (test_twin_closed_loop.cpp, test_recommendations.cpp).
#pragma once

#include <cmath>
#include <numbers>

#include "hdrive/twin/flexible_modes.h"

namespace hdrive::sim {

/// int_0^inf |e^{-zeta w t} sin(w_d t)| / w_d dt [s^2], by the trapezoid rule on 1000 steps per period.
inline double mode_l1(const twin::FlexibleMode& m) {
  const double w = 2.0 * std::numbers::pi * m.frequency, wd = w * std::sqrt(1.0 - m.damping * m.damping);
  const double dt = 2.0 * std::numbers::pi / wd / 1000.0;
  double sum = 0.0;
  for (double t = 0.0; t < 40.0 / (m.damping * w); t += dt) {
    sum += std::abs(std::exp(-m.damping * w * t) * std::sin(wd * t)) / wd * dt;
  }
  return sum;
}

}  // namespace hdrive::sim
