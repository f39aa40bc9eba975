#include "hdrive/control/servo_design.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hdrive/control/servo_frequency_response.h"

namespace hdrive {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("design_servo: " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Sections for lead ratio alpha, and K so that |L(e^{j wc T})| = 1.
void shape(ServoDesign& d, double alpha) {
  const double T = d.spec.sample_period;
  const double c = d.wc / std::tan(0.5 * d.wc * T);
  d.lead_ratio = alpha;
  d.wz = d.wc / std::sqrt(alpha);
  d.wp = d.wc * std::sqrt(alpha);
  d.lead = tustin_first_order(1.0 / d.wz, 1.0, 1.0 / d.wp, 1.0, c);
  d.low_pass = tustin_first_order(0.0, 1.0, 1.0 / d.wlp, 1.0, c);
  d.integrator_gain = d.wi / c;
  d.K = 1.0;
  d.K = 1.0 / std::abs(servo_open_loop_response(d, d.wc));
}

/// 180 + phase of L at wc [deg], phase taken in (-360, 0].
double margin_at_wc(const ServoDesign& d) {
  double phase = std::arg(servo_open_loop_response(d, d.wc));
  if (phase > 0.0) phase -= 2.0 * std::numbers::pi;
  return 180.0 + phase * 180.0 / std::numbers::pi;
}

}  // namespace

FirstOrderSection tustin_first_order(double n1, double n0, double d1, double d0, double c) {
  // s -> c (z - 1)/(z + 1):  ((n1 c + n0) z + (n0 - n1 c)) / ((d1 c + d0) z + (d0 - d1 c))
  const double den = d1 * c + d0;
  return FirstOrderSection{(n1 * c + n0) / den, (n0 - n1 * c) / den, (d0 - d1 * c) / den};
}

ServoDesign design_servo(const ServoSpec& spec) {
  require(positive(spec.crossover_hz), "crossover_hz must be finite and > 0");
  require(positive(spec.mass), "mass must be finite and > 0 kg");
  require(positive(spec.k_m), "k_m must be finite and > 0 N/A");
  require(positive(spec.sample_period), "sample_period must be finite and > 0 s");
  require(positive(spec.integrator_ratio), "integrator_ratio (wi/wc) must be finite and > 0");
  require(positive(spec.low_pass_ratio), "low_pass_ratio (wlp/wc) must be finite and > 0");
  require(std::isfinite(spec.max_lead_ratio) && spec.max_lead_ratio > 1.0, "max_lead_ratio must be finite and > 1");
  require(std::isfinite(spec.phase_margin_deg) && spec.phase_margin_deg > 0.0 && spec.phase_margin_deg < 90.0,
          "phase_margin_deg must be in (0, 90)");
  const double fs = 1.0 / spec.sample_period;
  require(spec.crossover_hz < fs / 20.0, "crossover " + std::to_string(spec.crossover_hz) +
                                             " Hz must stay below fs/20 = " + std::to_string(fs / 20.0) + " Hz");
  require(spec.low_pass_ratio * spec.crossover_hz < fs / 2.0, "low-pass corner wlp must stay below Nyquist");

  ServoDesign d;
  d.spec = spec;
  d.wc = 2.0 * std::numbers::pi * spec.crossover_hz;
  d.wi = spec.integrator_ratio * d.wc;
  d.wlp = spec.low_pass_ratio * d.wc;

  // The lead's phase at wc grows monotonically with alpha; bisect for the target, keeping the
  // upper end so the margin is never below it.
  double lo = 1.0;
  double hi = spec.max_lead_ratio;
  shape(d, hi);
  require(margin_at_wc(d) >= spec.phase_margin_deg,
          "a phase margin of " + std::to_string(spec.phase_margin_deg) + " deg at " +
              std::to_string(spec.crossover_hz) + " Hz needs a lead ratio above max_lead_ratio = " +
              std::to_string(spec.max_lead_ratio) + " at this sample period; lower the crossover");
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    shape(d, mid);
    (margin_at_wc(d) >= spec.phase_margin_deg ? hi : lo) = mid;
  }
  shape(d, hi);
  return d;
}

}  // namespace hdrive
