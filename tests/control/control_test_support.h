// Test-only helpers for the control tests: seeded random parameter sets and rigid3 stepping.
#pragma once

#include <algorithm>
#include <random>

#include "hdrive/model/rigid3.h"
#include "hdrive/model/rk4.h"

namespace hdrive::test {

/// One RK4 step (the model's rk4_step) of rigid3 (3.2) with the input held over dt.
inline Rigid3State rk4_rigid3(const Rigid3Params& p, const Rigid3State& x, const Vec2& u, double dt) {
  return rk4_step([&p](const Rigid3State& s, const Vec2& i) { return rigid3_derivative(p, s, i); }, x, u, dt);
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
