#include "hdrive/bridge/calibration.h"

#include <algorithm>
#include <cmath>

namespace hdrive::bridge {

double position_from_counts(const EncoderCalibration& c, std::int64_t counts, std::int64_t counts_at_home) {
  return c.home + static_cast<double>(c.sign) * static_cast<double>(counts - counts_at_home) / c.counts_per_unit;
}

std::int64_t counts_from_displacement(const EncoderCalibration& c, double displacement) {
  return static_cast<std::int64_t>(std::floor(static_cast<double>(c.sign) * c.counts_per_unit * displacement));
}

double volts_from_current(const AmplifierCalibration& c, double current) {
  return static_cast<double>(c.sign) * current / c.gain;
}

double current_from_volts(const AmplifierCalibration& c, double volts) {
  return static_cast<double>(c.sign) * c.gain * volts;
}

double dac_lsb(const DacCalibration& c) { return (c.v_max - c.v_min) / std::ldexp(1.0, c.bits); }

std::uint32_t dac_max_code(const DacCalibration& c) {
  return static_cast<std::uint32_t>((std::uint64_t{1} << c.bits) - 1u);
}

std::uint32_t dac_code(const DacCalibration& c, double volts) {
  const double v = std::isfinite(volts) ? volts : 0.0;
  const double top = static_cast<double>(dac_max_code(c));
  const double code = std::clamp(std::round((v - c.v_min) / dac_lsb(c)), 0.0, top);
  return static_cast<std::uint32_t>(code);
}

double dac_volts(const DacCalibration& c, std::uint32_t code) {
  return c.v_min + static_cast<double>(code) * dac_lsb(c);
}

double clamp_current(double current, double limit) { return std::clamp(current, -limit, limit); }

std::int64_t unwrap_counts(std::int64_t previous, std::uint32_t raw, int bits) {
  const std::int64_t modulus = std::int64_t{1} << bits;
  const std::int64_t mask = modulus - 1;
  // Step from the previous reading, taken modulo the counter width into [-modulus/2, modulus/2).
  std::int64_t delta = (static_cast<std::int64_t>(raw) - previous) & mask;
  if (delta >= modulus / 2) delta -= modulus;
  return previous + delta;
}

}  // namespace hdrive::bridge
