// Unit conversions against hand-derived values: counts <-> metres with signs and home offsets,
// amperes <-> volts, DAC quantisation and range clamping, counter unwrapping.
#include "hdrive/bridge/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hdrive::bridge {
namespace {

TEST(Calibration, PositionFromCountsWithSignAndHome) {
  const EncoderCalibration c{2000.0, 1, 0.25};
  // 500 counts past the homing count at 2000 counts/m: 0.25 m.
  EXPECT_DOUBLE_EQ(position_from_counts(c, 10500, 10000), 0.5);
  EXPECT_DOUBLE_EQ(position_from_counts(c, 10000, 10000), 0.25);
  const EncoderCalibration reversed{2000.0, -1, 0.25};
  EXPECT_DOUBLE_EQ(position_from_counts(reversed, 10500, 10000), 0.0);
  EXPECT_DOUBLE_EQ(position_from_counts(reversed, -1000, -500), 0.5);
}

TEST(Calibration, CountsFromDisplacementIsAnEdgeCounter) {
  const EncoderCalibration c{1000.0, 1, 0.0};
  EXPECT_EQ(counts_from_displacement(c, 0.0015), 1);
  EXPECT_EQ(counts_from_displacement(c, 0.0019999), 1);
  EXPECT_EQ(counts_from_displacement(c, -0.0005), -1);  // floor, not truncation
  const EncoderCalibration reversed{1000.0, -1, 0.0};
  EXPECT_EQ(counts_from_displacement(reversed, 0.0015), -2);
}

TEST(Calibration, CountsRoundTripWithinOneCount) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> pos(-0.5, 0.5);
  for (int sign : {1, -1}) {
    const EncoderCalibration c{1.0e6, sign, 0.3};
    for (int k = 0; k < 200; ++k) {
      const double p0 = pos(rng);
      const double p1 = pos(rng);
      const std::int64_t home = 777 + counts_from_displacement(c, p0);
      const std::int64_t now = 777 + counts_from_displacement(c, p1);
      // Measured = home position + displacement since homing, to one count.
      EXPECT_NEAR(position_from_counts(c, now, home), 0.3 + (p1 - p0), 1.0e-6 + 1e-12);
    }
  }
}

TEST(Calibration, VoltsAndAmperesBothWays) {
  const AmplifierCalibration a{0.8, 1};
  EXPECT_DOUBLE_EQ(volts_from_current(a, 2.0), 2.5);
  EXPECT_DOUBLE_EQ(current_from_volts(a, 2.5), 2.0);
  const AmplifierCalibration r{0.8, -1};
  EXPECT_DOUBLE_EQ(volts_from_current(r, 2.0), -2.5);
  EXPECT_DOUBLE_EQ(current_from_volts(r, -2.5), 2.0);
}

TEST(Calibration, DacQuantisationOffsetBinary) {
  const DacCalibration d{12, -10.0, 10.0};
  const double lsb = 20.0 / 4096.0;
  EXPECT_DOUBLE_EQ(dac_lsb(d), lsb);
  EXPECT_EQ(dac_max_code(d), 4095u);
  EXPECT_EQ(dac_code(d, 0.0), 2048u);
  EXPECT_DOUBLE_EQ(dac_volts(d, 2048u), 0.0);
  EXPECT_EQ(dac_code(d, -10.0), 0u);
  EXPECT_DOUBLE_EQ(dac_volts(d, 0u), -10.0);
  // 1 V is 204.8 steps above zero: nearest code 2253, 1.000977 V.
  EXPECT_EQ(dac_code(d, 1.0), 2253u);
  EXPECT_DOUBLE_EQ(dac_volts(d, 2253u), -10.0 + 2253.0 * lsb);
  EXPECT_EQ(dac_code(d, 0.6 * lsb), 2049u);
  EXPECT_EQ(dac_code(d, 0.4 * lsb), 2048u);
  EXPECT_EQ(dac_code(d, -0.6 * lsb), 2047u);
}

TEST(Calibration, DacClampsToRange) {
  const DacCalibration d{16, -10.0, 10.0};
  EXPECT_EQ(dac_code(d, 25.0), 65535u);
  EXPECT_EQ(dac_code(d, 10.0), 65535u);  // v_max itself is one step beyond the top code
  EXPECT_EQ(dac_code(d, -25.0), 0u);
  EXPECT_EQ(dac_code(d, std::nan("")), 32768u);
  EXPECT_EQ(dac_code(d, INFINITY), 32768u);
  const DacCalibration asym{8, -5.0, 15.0};
  EXPECT_EQ(dac_code(asym, 0.0), 64u);  // 5 V / (20/256 V)
  EXPECT_DOUBLE_EQ(dac_volts(asym, 255u), 15.0 - 20.0 / 256.0);
}

TEST(Calibration, DacQuantisationErrorIsAtMostHalfAStep) {
  std::mt19937 rng(7);
  const DacCalibration d{16, -10.0, 10.0};
  std::uniform_real_distribution<double> v(-9.99, 9.99);
  for (int k = 0; k < 1000; ++k) {
    const double x = v(rng);
    EXPECT_LE(std::abs(dac_volts(d, dac_code(d, x)) - x), 0.5 * dac_lsb(d) + 1e-12);
  }
}

TEST(Calibration, ClampCurrent) {
  EXPECT_DOUBLE_EQ(clamp_current(7.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(clamp_current(-7.0, 5.0), -5.0);
  EXPECT_DOUBLE_EQ(clamp_current(1.5, 5.0), 1.5);
}

TEST(Calibration, UnwrapCountsAcrossTheCounterEnds) {
  // 24-bit counter: 16777216 counts.
  EXPECT_EQ(unwrap_counts(16777210, 5u, 24), 16777221);        // forward through the wrap
  EXPECT_EQ(unwrap_counts(3, 16777213u, 24), -3);              // backward through zero
  EXPECT_EQ(unwrap_counts(-3, 16777200u, 24), -16);
  EXPECT_EQ(unwrap_counts(5 * 16777216LL + 100, 90u, 24), 5 * 16777216LL + 90);
  EXPECT_EQ(unwrap_counts(0, 0xFFFFFFFFu, 32), -1);
  std::mt19937 rng(8);
  std::uniform_int_distribution<std::int64_t> start(-(1LL << 40), 1LL << 40);
  std::uniform_int_distribution<std::int64_t> step(-30000, 30000);
  for (int k = 0; k < 500; ++k) {
    const std::int64_t prev = start(rng);
    const std::int64_t next = prev + step(rng);
    const auto raw = static_cast<std::uint32_t>(((next % 65536) + 65536) % 65536);
    EXPECT_EQ(unwrap_counts(prev, raw, 16), next);
  }
}

}  // namespace
}  // namespace hdrive::bridge

namespace hdrive::bridge {
namespace {

TEST(Calibration, DigitalPolarity) {
  // Normally-closed switch (active low): an open circuit (0) is tripped.
  EXPECT_TRUE(input_active(0u, true));
  EXPECT_FALSE(input_active(1u, true));
  EXPECT_TRUE(input_active(1u, false));
  EXPECT_FALSE(input_active(0u, false));
  EXPECT_EQ(output_bit(true, false), 1u);
  EXPECT_EQ(output_bit(false, false), 0u);
  EXPECT_EQ(output_bit(true, true), 0u);
  EXPECT_EQ(output_bit(false, true), 1u);
}

}  // namespace
}  // namespace hdrive::bridge
