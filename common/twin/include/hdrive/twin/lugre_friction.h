// LuGre dynamic friction with stiction, for the link bearing (Canudas de Wit, Olsson, Astrom,
// Lischinsky, "A new model for control of systems with friction", IEEE TAC 40(3), 1995, eqs. 2-5):
//   z' = v - sigma0 |v| z / g(v),   g(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2)
//   F  = sigma0 z + sigma1 z' + sigma2 v                                    [N m, v in rad/s]
// z is the mean bristle deflection [rad]; |z| <= F_s / sigma0 holds for all time once it holds at
// the start (the paper's Property 1). Sticking: below the breakaway torque the link only deflects
// the bristles (presliding, z ~ torque / sigma0); sliding at constant v: F -> g(v) + sigma2 v.
// The z equation is stiff (rate sigma0 |v| / g(v), 1e4 1/s and more when sliding), so step() does
// not integrate it explicitly: with v held over the sub-step h it is linear in z and its exact
// solution is used, z(h) = z_ss + (z0 - z_ss) exp(-a h), a = sigma0 |v| / g(v), z_ss = v / a,
// stable for every h. The returned torque uses that z and the mean z' = (z(h) - z0) / h; only v is
// explicit, which makes the link side stable when h G (sigma1 + sigma2 + sigma0 h / 2) < 2, G the
// link's acceleration per unit torque (twin_plant.h checks it; docs/twin.md derives it).
#pragma once

namespace hdrive::twin {

struct LuGreParams {
  double sigma0 = 0.0;             ///< bristle stiffness [N m/rad]
  double sigma1 = 0.0;             ///< bristle damping [N m s/rad]
  double sigma2 = 0.0;             ///< viscous friction [N m s/rad]
  double coulomb = 0.0;            ///< F_c [N m]
  double stiction = 0.0;           ///< F_s >= F_c [N m]
  double stribeck_velocity = 0.0;  ///< v_s [rad/s]

  [[nodiscard]] bool active() const { return sigma0 > 0.0; }
  /// g(v) [N m].
  [[nodiscard]] double level(double v) const;
  /// Steady-state friction at constant rate v: g(v) sgn(v) + sigma2 v [N m].
  [[nodiscard]] double steady_state(double v) const;
};

class LuGreFriction {
 public:
  explicit LuGreFriction(const LuGreParams& p = {}) : p_(p) {}

  void reset(double z = 0.0) { z_ = z; }
  /// Advances z over h [s] with the rate v [rad/s] held; returns the friction torque along +v [N m].
  double step(double v, double h);

  [[nodiscard]] double deflection() const { return z_; }
  [[nodiscard]] const LuGreParams& params() const { return p_; }

 private:
  LuGreParams p_;
  double z_ = 0.0;
};

}  // namespace hdrive::twin
