#include "hdrive/control/servo_design.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "hdrive/control/servo_filter.h"
#include "hdrive/control/servo_frequency_response.h"
#include "hdrive/model/rigid3.h"

namespace hdrive {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

ServoSpec axis(double mass, double fs) {
  ServoSpec s;
  s.mass = mass;
  s.sample_period = 1.0 / fs;
  return s;
}

std::vector<ServoSpec> nominal_axes() {
  const Rigid3Params p;
  std::vector<ServoSpec> out;
  for (double fs : {1000.0, 2000.0, 4000.0, 10000.0}) {
    out.push_back(axis(p.m_x, fs));  // each Y motor
    out.push_back(axis(p.m_y, fs));  // X motor
  }
  return out;
}

TEST(ServoDesign, MeetsTargetPhaseMarginOnTheDiscreteLoopAt1To10kHz) {
  for (const ServoSpec& s : nominal_axes()) {
    const ServoDesign d = design_servo(s);
    const double wc = servo_crossover(d);
    EXPECT_NEAR(wc, 2.0 * kPi * s.crossover_hz, 1e-6 * wc) << "fs = " << 1.0 / s.sample_period;
    EXPECT_GE(servo_phase_margin_deg(d), s.phase_margin_deg - 1e-6) << "fs = " << 1.0 / s.sample_period;
    EXPECT_GE(d.lead_ratio, 1.0);
    EXPECT_LE(d.lead_ratio, s.max_lead_ratio);
  }
}

TEST(ServoDesign, CrossoverIsUniqueOnALogSweep) {
  for (const ServoSpec& s : nominal_axes()) {
    const ServoDesign d = design_servo(s);
    const double nyq = kPi / s.sample_period;
    int crossings = 0;
    double prev = std::abs(servo_open_loop_response(d, 1e-4 * nyq));
    for (int k = 1; k <= 20000; ++k) {
      const double w = 1e-4 * nyq * std::pow(0.9999e4, k / 20000.0);
      const double mag = std::abs(servo_open_loop_response(d, w));
      if ((prev - 1.0) * (mag - 1.0) < 0.0) ++crossings;
      prev = mag;
    }
    EXPECT_EQ(crossings, 1);
  }
}

TEST(ServoDesign, PrewarpedControllerEqualsTheContinuousOneAtCrossover) {
  const ServoDesign d = design_servo(axis(16.3, 2000.0));
  const cd s(0.0, d.wc);
  const cd c_cont = d.K * (s + d.wi) / s * (s / d.wz + 1.0) / (s / d.wp + 1.0) / (s / d.wlp + 1.0);
  const cd c_disc = servo_controller_response(d, d.wc);
  EXPECT_LT(std::abs(c_disc - c_cont), 1e-9 * std::abs(c_cont));
}

TEST(ServoDesign, ZohPlantMatchesTheStateSpaceDiscretisation) {
  // Double integrator x' = (v, g u): exact ZOH gives A = [1 T; 0 1], B = g [T^2/2; T].
  const double T = 1e-3, g = 74.4 / 10.0;
  for (double w : {1.0, 50.0, 700.0, 3000.0}) {
    const cd z = std::exp(cd(0.0, w * T));
    Eigen::Matrix2cd zI_A;
    zI_A << z - 1.0, -T, 0.0, z - 1.0;
    const Eigen::Vector2cd B(g * T * T / 2.0, g * T);
    const cd expected = (zI_A.inverse() * B)(0);
    const cd got = axis_plant_zoh_response(74.4, 10.0, T, w);
    EXPECT_LT(std::abs(got - expected), 1e-9 * std::abs(expected)) << "w = " << w;
  }
}

TEST(ServoDesign, FilterReproducesItsFrequencyResponse) {
  // Drive the actual ServoFilter with a sinusoid and extract its steady-state response by a DFT
  // over whole periods.
  const ServoDesign d = design_servo(axis(16.3, 2000.0));
  for (int period_samples : {400, 40, 10}) {
    ServoFilter f(d, 1e12);
    const double w = 2.0 * kPi / (period_samples * d.spec.sample_period);
    // Lead and low-pass transients decay within a few ms. The integrator keeps a constant offset
    // from the start-up, which a DFT over whole periods does not see.
    const int settle = 4000;
    const int n = period_samples * 20;
    cd acc(0.0, 0.0);
    for (int k = 0; k < settle + n; ++k) {
      const double u = std::sin(w * k * d.spec.sample_period);
      const double y = f.step(u).current;
      if (k >= settle) acc += y * std::exp(cd(0.0, -w * k * d.spec.sample_period));
    }
    // y = Im(C e^{jwt}) = (C e^{jwt} - conj(C) e^{-jwt}) / 2j, so sum y e^{-jwt} = n C / 2j.
    const cd measured = acc * 2.0 * cd(0.0, 1.0) / static_cast<double>(n);
    const cd expected = servo_controller_response(d, w);
    EXPECT_LT(std::abs(measured - expected), 1e-3 * std::abs(expected)) << "period " << period_samples;
  }
}

/// Product of two polynomials, coefficients highest power first.
std::vector<double> mul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

TEST(ServoDesign, DiscreteClosedLoopPolesAreInsideTheUnitCircle) {
  for (const ServoSpec& s : nominal_axes()) {
    const ServoDesign d = design_servo(s);
    const double T = s.sample_period;
    const double g = d.integrator_gain;
    // C(z) = K (b0 z + b1)/(z + a1) [lead] (b0 z + b1)/(z + a1) [low-pass] ((1+g) z + (g-1))/(z - 1)
    // P(z) z^-1 = (k_m/m) T^2/2 (z + 1) / ((z - 1)^2 z). Characteristic: den_C den_P + num_C num_P.
    const std::vector<double> den = mul(mul(mul({1.0, d.lead.a1}, {1.0, d.low_pass.a1}), {1.0, -1.0}),
                                        mul(mul({1.0, -1.0}, {1.0, -1.0}), {1.0, 0.0}));
    std::vector<double> num = mul(mul(mul({d.lead.b0, d.lead.b1}, {d.low_pass.b0, d.low_pass.b1}),
                                      {1.0 + g, g - 1.0}),
                                  {1.0, 1.0});
    const double gain = d.K * s.k_m / s.mass * T * T / 2.0;
    ASSERT_EQ(den.size(), 7u);
    ASSERT_EQ(num.size(), 5u);
    std::vector<double> ch = den;
    for (std::size_t i = 0; i < num.size(); ++i) ch[ch.size() - num.size() + i] += gain * num[i];
    const int n = static_cast<int>(ch.size()) - 1;
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) companion(0, i) = -ch[i + 1] / ch[0];
    for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
    const Eigen::VectorXcd poles = companion.eigenvalues();
    for (int i = 0; i < n; ++i) {
      EXPECT_LT(std::abs(poles(i)), 1.0 - 1e-6) << "fs = " << 1.0 / T << " pole " << poles(i);
    }
  }
}

/// Exact ZOH double integrator x'' = (k_m/m) i, with the current computed at k applied from k+1.
struct DelayedAxis {
  double gain, T, pos = 0.0, vel = 0.0, pending = 0.0;
  void apply(double current) {
    const double a = gain * pending;
    pos += vel * T + 0.5 * a * T * T;
    vel += a * T;
    pending = current;
  }
};

TEST(ServoDesign, StepResponseOfTheDiscreteLoopSettles) {
  for (const ServoSpec& s : nominal_axes()) {
    const ServoDesign d = design_servo(s);
    ServoFilter f(d, 1e9);
    DelayedAxis axis{s.k_m / s.mass, s.sample_period};
    const double step = 1e-3;
    const int n = static_cast<int>(2.0 / s.sample_period);
    double worst_late = 0.0;
    for (int k = 0; k < n; ++k) {
      const double e = step - axis.pos;
      if (k * s.sample_period > 0.5) worst_late = std::max(worst_late, std::abs(e));
      axis.apply(f.step(e).current);
    }
    EXPECT_LT(worst_late, 0.02 * step) << "fs = " << 1.0 / s.sample_period;
    EXPECT_LT(std::abs(step - axis.pos), 1e-3 * step) << "fs = " << 1.0 / s.sample_period;
  }
}

TEST(ServoDesign, RejectsSpecsOutsideTheRecipe) {
  ServoSpec s = axis(16.3, 2000.0);
  s.crossover_hz = 100.0;  // = fs/20
  EXPECT_THROW((void)design_servo(s), std::invalid_argument);
  s = axis(-1.0, 2000.0);
  EXPECT_THROW((void)design_servo(s), std::invalid_argument);
  s = axis(16.3, 2000.0);
  s.phase_margin_deg = 85.0;  // unreachable with alpha <= 36
  EXPECT_THROW((void)design_servo(s), std::invalid_argument);
  s = axis(16.3, 2000.0);
  s.sample_period = std::nan("");
  EXPECT_THROW((void)design_servo(s), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive
