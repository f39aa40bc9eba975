// Friction in a linear motor's guide (X, Y1, Y2): Coulomb + viscous + Stribeck, a static map
// (Olsson, Astrom, Canudas de Wit, Gafvert, Lischinsky, "Friction models and friction
// compensation", European Journal of Control 4 (1998) 176-195, section 3):
//   F(v) = (F_c + (F_s - F_c) exp(-(v/v_s)^2)) sgn_eps(v) + F_v v               [N, v in m/s]
// sgn is regularised, sgn_eps(v) = tanh(v / v_eps), so that a friction force held over a sub-step
// (explicit in v, twin_plant.h) stays stable: its slope at v = 0 is F_s / v_eps + F_v, and the
// twin checks h * slope / m_eff < 2 at construction. The map has no true stiction (below F_s an
// axis creeps at |v| <= v_eps atanh(F / F_s)); the servo holds the axes, the link's stiction is
// LuGre (lugre_friction.h). All zero: no friction.
#pragma once

#include <algorithm>
#include <cmath>

namespace hdrive::twin {

struct AxisFriction {
  double coulomb = 0.0;            ///< F_c [N]
  double stiction = 0.0;           ///< F_s >= F_c, the level at v -> 0 [N]
  double stribeck_velocity = 0.0;  ///< v_s [m/s] (> 0 when F_s > F_c)
  double viscous = 0.0;            ///< F_v [N s/m]

  [[nodiscard]] bool active() const { return coulomb > 0.0 || stiction > 0.0 || viscous > 0.0; }

  /// The Stribeck level g(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2) [N].
  [[nodiscard]] double level(double v) const {
    if (!(stribeck_velocity > 0.0)) return coulomb;
    const double r = v / stribeck_velocity;
    return coulomb + (stiction - coulomb) * std::exp(-r * r);
  }
  /// Friction force along +v (opposes the motion when subtracted) [N]; smoothing v_eps > 0 [m/s].
  [[nodiscard]] double force(double v, double smoothing) const {
    return level(v) * std::tanh(v / smoothing) + viscous * v;
  }
  /// An upper bound of |dF/dv| over all v: the Stribeck term's slope is at most F_s / v_eps at
  /// v = 0 plus the Stribeck decay 2 (F_s - F_c) / (v_s sqrt(2 e)) at most [N s/m].
  [[nodiscard]] double max_slope(double smoothing) const {
    const double decay = stribeck_velocity > 0.0 ? 2.0 * (stiction - coulomb) / (stribeck_velocity * std::sqrt(2.0 * std::exp(1.0))) : 0.0;
    return std::max(stiction, coulomb) / smoothing + decay + viscous;
  }
};

}  // namespace hdrive::twin
