// Low-level PI lead/lag servo per motor (X, Y1, Y2), on the axis model P(s) = k_m / (m s^2) [m/A]:
//
//   C(s) = K (s + wi)/s * (s/wz + 1)/(s/wp + 1) * 1/(s/wlp + 1)   [A/m]
//
// Recipe (control-notes.md): wi = wc/10, wlp = 10 wc, lead centred on wc (wz = wc/sqrt(alpha),
// wp = wc sqrt(alpha)). alpha is not fixed at 9: design_servo() picks the smallest alpha for which
// the DISCRETE open loop L(e^{jwT}) = C(z) P_zoh(z) z^-1 has the target phase margin at wc, so the
// phase lost to the zero-order hold (wc T/2) and the computation delay (wc T) is bought back.
// K then puts |L| = 1 exactly at wc. Each first-order factor is discretised with Tustin
// prewarped at wc.
//
// Chosen numbers (ServoSpec defaults): crossover 30 Hz on both axes, at 2 kHz sampling (wc is
// below fs/20 and well below the 85 Hz first resonance of Appendix A.5), phase margin 40 deg.
// At 2 kHz this gives alpha ~ 13; at 1 kHz ~ 26; at 10 kHz ~ 9.
// Axis masses: the X motor moves m_y (Table 4.1); each Y motor moves m_x (i_Y1 and i_Y2 each push
// half of the Y-moving mass 2 m_x, (3.2)-(3.3)).
#pragma once

namespace hdrive {

struct ServoSpec {
  double crossover_hz = 30.0;       ///< open-loop crossover fc [Hz], wc = 2 pi fc
  double phase_margin_deg = 40.0;   ///< target phase margin of the discrete open loop [deg]
  double mass = 1.0;                ///< moved mass [kg]
  double k_m = 74.4;                ///< motor constant [N/A]
  double sample_period = 5e-4;      ///< T [s]
  double integrator_ratio = 0.1;    ///< wi / wc
  double low_pass_ratio = 10.0;     ///< wlp / wc
  double max_lead_ratio = 36.0;     ///< largest allowed alpha = wp / wz
};

/// One first-order section y_k = b0 u_k + b1 u_{k-1} - a1 y_{k-1}.
struct FirstOrderSection {
  double b0 = 1.0;
  double b1 = 0.0;
  double a1 = 0.0;
};

/// Continuous parameters and their Tustin (prewarped at wc) discretisation.
/// C(z) = K * lead(z) * low_pass(z) * (1 + integrator_gain (z + 1)/(z - 1)),
/// which equals K * Tustin[(s + wi)/s] * Tustin[lead] * Tustin[low-pass] exactly.
struct ServoDesign {
  ServoSpec spec{};
  double wc = 0.0;    ///< [rad/s]
  double K = 0.0;     ///< [A/m]
  double wi = 0.0;    ///< [rad/s]
  double wz = 0.0;    ///< [rad/s]
  double wp = 0.0;    ///< [rad/s]
  double wlp = 0.0;   ///< [rad/s]
  double lead_ratio = 0.0;  ///< alpha = wp / wz
  FirstOrderSection lead{};
  FirstOrderSection low_pass{};
  double integrator_gain = 0.0;  ///< wi / c with c = wc / tan(wc T / 2)
};

/// Tustin, prewarped with c = wc / tan(wc T/2), of (n1 s + n0) / (d1 s + d0).
[[nodiscard]] FirstOrderSection tustin_first_order(double n1, double n0, double d1, double d0, double c);

/// Design for spec. Throws std::invalid_argument for non-finite or non-positive inputs, for
/// wc >= (pi/10)/T (i.e. fc >= fs/20), or when the target phase margin needs alpha > max_lead_ratio.
[[nodiscard]] ServoDesign design_servo(const ServoSpec& spec);

}  // namespace hdrive
