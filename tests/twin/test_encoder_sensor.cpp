// Encoders and noise (encoder_sensor.h, gaussian_noise.h): the quantisation step, the noise's
// statistics for a seed, and rates from positions as the bridge estimates them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrive/twin/encoder_sensor.h"
#include "hdrive/twin/gaussian_noise.h"
#include "twin_fixture.h"

namespace hdrive::twin {
namespace {

TEST(EncoderSensor, PositionsMoveInWholeCountsAndStayWithinHalfACount) {
  SensorParams s;
  s.resolution = {1e-6, 1e-6, 1e-6, 2 * std::numbers::pi / 8000};
  EncoderSensor e(s);
  e.set_period(5e-4);
  e.reset({}, {});
  double previous = 0.0;
  int steps = 0;
  for (int k = 0; k < 5000; ++k) {
    const double x = 3.3e-7 * k;  // 0.66 mm/s: a third of a count per sample
    e.sample(MachinePosition{x, 0.0, 0.0, 1e-4 * k}, {});
    const double counts = e.position().x / 1e-6;
    ASSERT_NEAR(counts, std::round(counts), 1e-6);
    ASSERT_LE(std::abs(e.position().x - x), 0.5e-6 * (1 + 1e-9));
    ASSERT_LE(std::abs(e.position().theta - 1e-4 * k), 0.5 * 2 * std::numbers::pi / 8000 * (1 + 1e-9));
    const double step = e.position().x - previous;
    if (step != 0.0) {
      ASSERT_NEAR(step, 1e-6, 1e-15);
      ++steps;
    }
    previous = e.position().x;
  }
  EXPECT_EQ(steps, static_cast<int>(std::round(3.3e-7 * 4999 / 1e-6)));  // one step per count passed
}

TEST(GaussianNoise, SameSeedSameSequenceAndTheStatisticsOfAStandardNormal) {
  // N = 400000 samples: the sample mean has standard deviation 1/sqrt(N) = 1.6e-3 and the sample
  // variance sqrt(2/N) = 2.2e-3; bounds at 5 of those (a seeded, fixed sequence: no flakiness, and
  // a wrong transform, e.g. a missing factor of 2 in -2 ln u, is off by far more).
  constexpr int n = 400000;
  GaussianNoise a(17), b(17), c(18);
  double sum = 0, sum2 = 0, sum4 = 0;
  int differ = 0;
  for (int k = 0; k < n; ++k) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    differ += x != c.next() ? 1 : 0;
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  EXPECT_EQ(differ, n);
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));  // the fourth moment of a normal: Var(x^4) = 105 - 9
}

TEST(EncoderSensor, NoiseHasTheConfiguredDeviationAndResetRestartsIt) {
  SensorParams s;
  s.noise = {5e-7, 0.0, 0.0, 0.0};
  s.seed = 17;
  EncoderSensor e(s);
  e.set_period(5e-4);
  e.reset({}, {});
  constexpr int n = 200000;
  double sum2 = 0;
  double first = 0;
  for (int k = 0; k < n; ++k) {
    e.sample(MachinePosition{0.1, 0.2, 0.3, 0.4}, {});
    if (k == 0) first = e.position().x;
    sum2 += (e.position().x - 0.1) * (e.position().x - 0.1);
    ASSERT_EQ(e.position().y1, 0.2);  // no noise configured there
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 5e-7, 5e-7 * 5.0 * std::sqrt(0.5 / n));
  e.reset({}, {});  // the same sequence again: the first sample after reset is the first one of the run
  e.sample(MachinePosition{0.1, 0.2, 0.3, 0.4}, {});
  EXPECT_EQ(e.position().x, first);
  EXPECT_NE(first, 0.1);
}

TEST(EncoderSensor, RatesFromPositionsConvergeToAConstantVelocity) {
  // The bridge's estimator has DC gain 1: a constant 0.1 m/s is estimated exactly (to rounding
  // and half a count per sample, here no quantisation) once the pole a^k has decayed.
  SensorParams s;
  s.velocity_cutoff = 200.0;
  EncoderSensor e(s);
  e.set_period(5e-4);
  e.reset({}, {});
  for (int k = 1; k <= 200; ++k) e.sample(MachinePosition{0.1 * 5e-4 * k, 0, 0, 0}, {});
  EXPECT_NEAR(e.velocity().x, 0.1, 1e-9);
}

}  // namespace
}  // namespace hdrive::twin
