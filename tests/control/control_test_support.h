// Test-only helpers for the control tests: seeded random parameter sets and a tiny RK4 step.
#pragma once

#include <random>

#include "hdrive/model/rigid3.h"

namespace hdrive::test {

/// Classical RK4 step of rigid3 with the input held over dt.
inline Rigid3State rk4_rigid3(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double dt) {
  const Rigid3State k1 = rigid3_derivative(p, x, u);
  const Rigid3State k2 = rigid3_derivative(p, x + 0.5 * dt * k1, u);
  const Rigid3State k3 = rigid3_derivative(p, x + 0.5 * dt * k2, u);
  const Rigid3State k4 = rigid3_derivative(p, x + dt * k3, u);
  return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Table 4.1 with every parameter scaled by a random factor; I is kept above m3 l^2 (I = I3 + m3 l^2).
inline Rigid3Params perturbed_params(std::mt19937_64& rng) {
  Rigid3Params p;
  p.k_m *= uniform(rng, 0.5, 2.0);
  p.m_x *= uniform(rng, 0.3, 3.0);
  p.m_y *= uniform(rng, 0.3, 3.0);
  p.m_3 *= uniform(rng, 0.5, 10.0);
  p.l *= uniform(rng, 0.5, 2.0);
  p.I = std::max(p.I * uniform(rng, 0.3, 5.0), p.m_3 * p.l * p.l * uniform(rng, 1.05, 2.0));
  p.friction.c_s *= uniform(rng, 0.0, 5.0);
  p.friction.c_v *= uniform(rng, 0.0, 5.0);
  p.friction.varphi *= uniform(rng, 0.1, 3.0);
  return p;
}

}  // namespace hdrive::test
