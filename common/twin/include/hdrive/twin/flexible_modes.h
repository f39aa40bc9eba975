// Flexible modes between motor force and measured position (Appendix A.5, Figure A.9: resonances
// near 85 Hz and 155 Hz, from R. Merrie's harmonic analysis of the H-drive). Each mode adds a
// lightly damped second-order term to the measured position of an axis driven by that axis'
// motor force F = k_m i (the usual additive modal form of a motion system, e.g. Steinbuch,
// Oomen, "Advanced motion control", and Lambrechts et al. 2005 in control-notes.md):
//   P(s) = 1 / (m s^2) + sum_i g_i / (s^2 + 2 zeta_i w_i s + w_i^2)
//   q_i'' + 2 zeta_i w_i q_i' + w_i^2 q_i = g_i F,     measured = rigid + sum_i q_i
// g_i = 1 / (modal mass) [1/kg], per axis group (X, and Y1/Y2). A mode is measured, not fed back
// into the rigid body (its modal mass is large against the rigid-body masses: a measurement-side
// model). ModeFilter integrates one mode exactly under a force held over h (zero-order hold):
//   x+ = Phi x + Gamma F,  Phi = e^{A h},  Gamma = A^-1 (Phi - I) B,  x = (q, q'),
// in closed form for 0 < zeta < 1; the response at the peak w_i sqrt(1 - 2 zeta^2) is
// g_i / (2 zeta_i sqrt(1 - zeta_i^2) w_i^2).
#pragma once

#include "hdrive/model/types.h"

namespace hdrive::twin {

struct FlexibleMode {
  double frequency = 0.0;  ///< f_i = w_i / 2 pi [Hz]
  double damping = 0.0;    ///< zeta_i, 0 < zeta < 1
  double gain_x = 0.0;     ///< g_i on the X axis [1/kg]; 0: not seen on X
  double gain_y = 0.0;     ///< g_i on Y1 and Y2 [1/kg]; 0: not seen on Y

  [[nodiscard]] bool active() const { return gain_x > 0.0 || gain_y > 0.0; }
};

/// One mode's exact ZOH discretisation for a step h, applied to unit input gain.
class ModeFilter {
 public:
  ModeFilter() = default;
  /// Frequency [Hz], damping (0 < zeta < 1), step h [s].
  ModeFilter(double frequency, double damping, double h);

  /// x+ = Phi x + Gamma u for the held input u (= g F) [m/s^2].
  [[nodiscard]] Vec2 next(const Vec2& x, double u) const { return phi_ * x + gamma_ * u; }
  [[nodiscard]] const Mat2& phi() const { return phi_; }
  [[nodiscard]] const Vec2& gamma() const { return gamma_; }

 private:
  Mat2 phi_ = Mat2::Identity();
  Vec2 gamma_ = Vec2::Zero();
};

}  // namespace hdrive::twin
