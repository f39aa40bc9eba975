// Second-order chained form of rigid3 (3.2), the coordinates of Appendix A's controller [1].
//
// Literature (Aneke, Nijmeijer, de Jager, Int. J. Robust Nonlinear Control 13 (2003) 95-115, the
// report's [1]; the centre-of-percussion coordinates of the PPR manipulator): with the link's
// centre of percussion at K = I / (m3 l) from the pivot,
//   x1 = r_x + K cos(th),   x2 = tan(th),   x3 = r_y + K sin(th)                          (C.1)
// turn the frictionless link dynamics into the second-order chained form
//   x1'' = u1,   x2'' = u2,   x3'' = x2 u1.                                               (C.2)
//
// Derived here for hdrive's axes (ours; rigid3.h, machine_coordinates.h). Write c = cos th,
// s = sin th, w = th', a = c r_x'' + s r_y'' (acceleration of the pivot along the link) and
// b = s r_x'' - c r_y''. The third row of (3.2) is I th'' = m3 l b - tau_f(w), so
//   x1'' = c (a - K w^2) + s tau_f/(m3 l),   x3'' = s (a - K w^2) - c tau_f/(m3 l),
//   x2'' = th''/c^2 + 2 s w^2/c^3.
// Input feedback (ours): for given (u1, u2) take th''_d = c^2 u2 - 2 tan(th) w^2 and
//   a = (u1 - s tau_f/(m3 l))/c + K w^2,   b = K th''_d + tau_f/(m3 l),
//   nu = (r_x'', r_y'') = (c a + s b, s a - c b),
// and the IO-linearizing law (io_linearizing_law.h) turns nu into currents. On the controller's
// model this gives x1'' = u1 and x2'' = u2 exactly (the model's bearing friction compensated) and
//   x3'' = x2 u1 + delta,   delta = -tau_f(th') / (m3 l cos th):                           (C.3)
// the link is unactuated, so its friction cannot be cancelled; it perturbs the third equation.
//
// Domain (ours): cos(th) >= cos(theta_max), i.e. th within theta_max of 0 modulo 2 pi, with
// theta_max < pi/2 (default 60 degrees, where 1/cos th, the feedback's gain on u1, is 2 and
// x2 = tan th is 1.73). At cos th = 0 the map is singular (x2 infinite); on the other half
// (cos th < 0) (C.1) is defined but the inverse's atan branch is the wrong one. Finite states
// outside are refused with ControlStatus::outside_domain, non-finite ones with invalid_input;
// nothing throws or allocates per call. The inverse returns th in [-theta_max, theta_max], so
// a round trip agrees modulo 2 pi.
#pragma once

#include "hdrive/control/control_status.h"
#include "hdrive/model/rigid3.h"
#include "hdrive/model/types.h"

namespace hdrive {

/// Chained-form state (x1, x2, x3, x1', x2', x3') of (C.1) [m, 1, m, m/s, 1/s, m/s].
using ChainedState = Vec6;

struct ChainedFormDomain {
  double theta_max = 1.0471975511965976;  ///< pi/3 [rad]; must be in (0, pi/2)
};

class ChainedForm {
 public:
  /// Throws std::invalid_argument for a model without a link (m3 l <= 0 or I <= 0) or theta_max
  /// outside (0, pi/2).
  explicit ChainedForm(const Rigid3Params& model, ChainedFormDomain domain = {});

  /// The centre-of-percussion distance K = I / (m3 l) [m] (0.1333 m for Table 4.1).
  [[nodiscard]] double K() const { return K_; }
  [[nodiscard]] const ChainedFormDomain& domain() const { return domain_; }

  /// ok, invalid_input (non-finite) or outside_domain.
  [[nodiscard]] ControlStatus check(const Rigid3State& x) const;
  /// (C.1) and its time derivative; `z` is written only when the status is ok.
  [[nodiscard]] ControlStatus to_chained(const Rigid3State& x, ChainedState& z) const;
  /// The inverse of (C.1): th = atan(x2) in [-theta_max, theta_max]; refuses |x2| > tan theta_max.
  [[nodiscard]] ControlStatus from_chained(const ChainedState& z, Rigid3State& x) const;
  /// The output accelerations nu = (r_x'', r_y'') [m/s^2] that give x1'' = u1, x2'' = u2 on the
  /// model at state x (see the header comment); `nu` is written only when the status is ok.
  [[nodiscard]] ControlStatus accelerations(const Rigid3State& x, const Vec2& u, Vec2& nu) const;
  /// (x1'', x2'', x3'') for link-coordinate accelerations qdd = (r_x'', r_y'', th'') at x (no
  /// domain check: the caller has one).
  [[nodiscard]] Vec3 chained_accelerations(const Rigid3State& x, const Vec3& qdd) const;
  /// delta of (C.3) [m/s^2]: what the model's bearing friction adds to x3'' - x2 u1.
  [[nodiscard]] double third_equation_perturbation(const Rigid3State& x) const;

 private:
  /// check() given c = cos(x(2)), which to_chained and accelerations compute anyway.
  [[nodiscard]] ControlStatus check(const Rigid3State& x, double c) const;
  Rigid3Params model_;
  ChainedFormDomain domain_;
  double K_;
  double cos_min_;
  double ml_;
};

}  // namespace hdrive
