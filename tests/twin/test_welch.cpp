// Welch spectrum (welch.h) on a known sinusoid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "hdrive/twin/welch.h"

namespace hdrive::twin {
namespace {

TEST(Welch, ASineOnABinPeaksThereAndItsPowerIsHalfTheAmplitudeSquared) {
  // fs = 2 kHz, n = 1024: bins of 1.953125 Hz; 85.9375 Hz is bin 44. The Hann window spreads the
  // line over bins 43..45 (half-height neighbours) and sum P fs/n = A^2/2 exactly (Parseval; the
  // window's cross terms vanish on a bin away from 0 and fs/2): bound 1e-9 relative for rounding.
  const double fs = 2000.0, a = 3e-5, f0 = 44 * fs / 1024;
  std::vector<double> x(20000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.7 + a * std::sin(2 * std::numbers::pi * f0 * static_cast<double>(k) / fs + 0.3);
  const Spectrum s = welch(x, fs, 1024, 512);
  const auto peak = std::max_element(s.power.begin(), s.power.end()) - s.power.begin();
  EXPECT_EQ(s.frequency[static_cast<std::size_t>(peak)], f0);
  double total = 0.0;
  for (double p : s.power) total += p * fs / 1024;
  EXPECT_NEAR(total, a * a / 2, 1e-9 * a * a / 2);
  EXPECT_NEAR(s.power[43] / s.power[44], 0.25, 1e-9);  // Hann: |W(1 bin)| = 1/2 of |W(0)|
  EXPECT_LT(s.power[50], 1e-12 * s.power[44]);         // the mean (0.7) is removed, no leakage far away
}

TEST(Welch, BadArgumentsAreRefused) {
  const std::vector<double> x(100, 0.0);
  EXPECT_THROW((void)welch(x, 1000.0, 100, 0), std::invalid_argument);
  EXPECT_THROW((void)welch(x, 1000.0, 64, 64), std::invalid_argument);
  EXPECT_THROW((void)welch(x, 1000.0, 128, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::twin
