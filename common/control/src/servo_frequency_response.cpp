#include "hdrive/control/servo_frequency_response.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace hdrive {

namespace {

using cd = std::complex<double>;

cd section_response(const FirstOrderSection& s, cd z_inv) { return (s.b0 + s.b1 * z_inv) / (1.0 + s.a1 * z_inv); }

cd z_of(double w, double T) { return std::exp(cd(0.0, w * T)); }

}  // namespace

cd servo_controller_response(const ServoDesign& d, double w) {
  const cd z = z_of(w, d.spec.sample_period);
  const cd z_inv = 1.0 / z;
  const cd pi_part = 1.0 + d.integrator_gain * (z + 1.0) / (z - 1.0);
  return d.K * section_response(d.lead, z_inv) * section_response(d.low_pass, z_inv) * pi_part;
}

cd axis_plant_zoh_response(double k_m, double mass, double T, double w) {
  const cd z = z_of(w, T);
  return (k_m / mass) * T * T * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0));
}

cd servo_open_loop_response(const ServoDesign& d, double w) {
  const double T = d.spec.sample_period;
  return servo_controller_response(d, w) * axis_plant_zoh_response(d.spec.k_m, d.spec.mass, T, w) / z_of(w, T);
}

double servo_crossover(const ServoDesign& d) {
  const double nyquist = std::numbers::pi / d.spec.sample_period;
  const double w_lo = 1e-5 * nyquist;
  const double w_hi = 0.999 * nyquist;
  constexpr int kPoints = 4000;
  const double ratio = std::pow(w_hi / w_lo, 1.0 / (kPoints - 1));
  auto above = [&](double w) { return std::abs(servo_open_loop_response(d, w)) >= 1.0; };
  double w_prev = w_lo;
  bool prev_above = above(w_prev);
  for (int k = 1; k < kPoints; ++k) {
    const double w = w_prev * ratio;
    const bool now_above = above(w);
    if (prev_above && !now_above) {
      double a = w_prev;
      double b = w;
      for (int it = 0; it < 100; ++it) {
        const double m = std::sqrt(a * b);
        (above(m) ? a : b) = m;
      }
      return std::sqrt(a * b);
    }
    w_prev = w;
    prev_above = now_above;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double servo_phase_margin_deg(const ServoDesign& d) {
  const double wc = servo_crossover(d);
  if (!std::isfinite(wc)) return std::numeric_limits<double>::quiet_NaN();
  double phase = std::arg(servo_open_loop_response(d, wc));
  if (phase > 0.0) phase -= 2.0 * std::numbers::pi;
  return 180.0 + phase * 180.0 / std::numbers::pi;
}

}  // namespace hdrive
