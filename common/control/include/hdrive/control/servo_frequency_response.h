// Frequency responses of the DISCRETE servo loop (servo_design.h), evaluated at z = e^{j w T}:
//   L(z) = C(z) * P_zoh(z) * z^-1,
//   P_zoh(z) = (k_m/m) T^2 (z + 1) / (2 (z - 1)^2)   (ZOH-discretised double integrator k_m/(m s^2)),
//   z^-1 = one sample of computation delay.
// Crossover and phase margin are found numerically from L, not from the design formulas.
#pragma once

#include <complex>

#include "hdrive/control/servo_design.h"

namespace hdrive {

/// C(e^{jwT}) from the discrete coefficients [A/m]; w in rad/s.
[[nodiscard]] std::complex<double> servo_controller_response(const ServoDesign& d, double w);

/// P_zoh(e^{jwT}) [m/A] for gain k_m/m.
[[nodiscard]] std::complex<double> axis_plant_zoh_response(double k_m, double mass, double T, double w);

/// L(e^{jwT}) = C P_zoh e^{-jwT} on the design's own axis model.
[[nodiscard]] std::complex<double> servo_open_loop_response(const ServoDesign& d, double w);

/// Gain crossover [rad/s]: |L| = 1, found by a log-spaced sweep below Nyquist and bisection.
/// Returns NaN when |L| does not cross 1.
[[nodiscard]] double servo_crossover(const ServoDesign& d);

/// Phase margin [deg] = 180 + arg L at the numerically found crossover, with arg in (-360, 0].
[[nodiscard]] double servo_phase_margin_deg(const ServoDesign& d);

}  // namespace hdrive
