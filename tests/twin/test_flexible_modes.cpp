// Flexible modes (flexible_modes.h): the resonance frequencies from a computed frequency response.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "hdrive/twin/flexible_modes.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FlexibleModes, TheZohDiscretisationMatchesTheContinuousStepResponse) {
  // Step response of q'' + 2 zeta w q' + w^2 q = u, u = 1 from rest: q(t) = (1 - e^{-zeta w t}
  // (cos wd t + zeta w / wd sin wd t)) / w^2; the ZOH discretisation is exact for a held input.
  const double f = 85.0, zeta = 0.02, h = 5e-4;
  const ModeFilter m(f, zeta, h);
  const double w = 2 * kPi * f, wd = w * std::sqrt(1 - zeta * zeta);
  Vec2 x = Vec2::Zero();
  for (int k = 1; k <= 400; ++k) {
    x = m.next(x, 1.0);
    const double t = k * h;
    const double q = (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t))) / (w * w);
    ASSERT_NEAR(x(0), q, 1e-12 / (w * w)) << k;
  }
}

/// Amplitude of the twin's modal X displacement per newton of X motor force at f [Hz]: a sine
/// current through the twin at 16 kHz, lock-in over whole periods after the transient.
double measured_gain(Rigid3Twin& plant, double f, double period, double k_m) {
  plant.reset(LinkState{});
  const double w = 2 * kPi * f;
  const int settle = static_cast<int>(1.6 / period);  // zeta w t >= 0.02 * 2 pi * 85 * 1.6 = 17
  const int cycles = 20;
  const int n = static_cast<int>(std::lround(cycles / (f * period)));
  std::complex<double> acc = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * period;
    EXPECT_EQ(plant.step({std::sin(w * t) / k_m, 0.0, 0.0}, period), PlantStatus::ok);
    if (k >= settle) acc += plant.modal_displacement().x * std::exp(std::complex<double>(0, -w * (t + period)));
  }
  return 2.0 * std::abs(acc) / n;
}

TEST(FlexibleModes, TheFrequencyResponsePeaksAtTheConfiguredResonances) {
  // |G(jw)| = g / sqrt((wn^2 - w^2)^2 + (2 zeta wn w)^2) peaks at wn sqrt(1 - 2 zeta^2): 84.97 Hz
  // and 154.94 Hz, so on a 1 Hz grid the largest values sit at 85 and 155 Hz. The ZOH of a sine
  // sampled at 16 kHz changes the gain by sinc(pi f / fs) (1.5e-4 at 155 Hz) and adds images at
  // fs -+ f that the mode attenuates by (f_n / fs)^2 more: the measured gain is the analytic one
  // within 1e-3 (the lock-in over whole periods is exact, the transient is e^{-17}).
  const Rigid3Params p = testing::decoupled_rigid3();
  TwinEffects e;
  e.modes[0] = FlexibleMode{85.0, 0.02, 1.09e-3, 0.0};
  e.modes[1] = FlexibleMode{155.0, 0.02, 1.09e-3, 0.0};
  const double period = 1.0 / 16000.0;
  auto plant = testing::make_twin(p, e, period);
  const auto analytic = [&](double f) {
    std::complex<double> sum = 0.0;
    for (const FlexibleMode& m : e.modes) {
      const double wn = 2 * kPi * m.frequency, w = 2 * kPi * f;
      sum += m.gain_x / std::complex<double>(wn * wn - w * w, 2 * m.damping * wn * w);
    }
    return std::abs(sum);
  };
  for (double f0 : {85.0, 155.0}) {
    const double at = measured_gain(plant, f0, period, p.k_m);
    EXPECT_GT(at, measured_gain(plant, f0 - 1.0, period, p.k_m)) << f0;
    EXPECT_GT(at, measured_gain(plant, f0 + 1.0, period, p.k_m)) << f0;
    EXPECT_NEAR(at, analytic(f0), 1e-3 * analytic(f0)) << f0;
  }
  // Between the modes the response is far below either peak (an antiresonance-free sum here).
  EXPECT_LT(measured_gain(plant, 120.0, period, p.k_m), 0.1 * analytic(85.0));
}

TEST(FlexibleModes, AModeAppearsInTheMeasuredPositionOnlyOnTheAxesItIsConfiguredFor) {
  // Mode 1 on X and Y, mode 2 on X only (as the report's spectra: 155 Hz not in r_x).
  const Rigid3Params p = testing::decoupled_rigid3();
  TwinEffects e;
  e.modes[0] = FlexibleMode{85.0, 0.02, 1.09e-3, 3.36e-4};
  e.modes[1] = FlexibleMode{155.0, 0.02, 1.09e-3, 0.0};
  auto plant = testing::make_twin(p, e, 5e-4);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(plant.step({0.0, 1.0, 1.0}, 5e-4), PlantStatus::ok);
  EXPECT_EQ(plant.modal_displacement().x, 0.0);
  EXPECT_GT(plant.modal_displacement().y1, 0.0);
  EXPECT_NEAR(plant.machine_position().y1 - plant.base().machine_position().y1, plant.modal_displacement().y1, 1e-15);
}

}  // namespace
}  // namespace hdrive::twin
