// Unit conversions of the hardware bridge: encoder counts <-> metres/radians, amperes <-> volts at
// an amplifier input, volts <-> DAC codes. Pure functions, no I/O, nothing allocates or throws;
// they are the only place the bridge's electrical and mechanical units meet, and both device
// drivers (comedi, emulated) and BridgeNode use them. Values are validated by bridge_config.h.
//
//   position  = home + sign * (counts - counts_at_home) / counts_per_unit        [m or rad]
//   volts     = sign * current / gain                                            [V]
//   current   = sign * gain * volts                                              [A]
//   lsb       = (v_max - v_min) / 2^bits,  code = round((volts - v_min) / lsb) clamped to
//               [0, 2^bits - 1],  volts(code) = v_min + code * lsb              (offset binary)
// With a symmetric range (v_min = -v_max), zero volts is exactly code 2^(bits-1), and the top
// code is v_max - lsb (the usual bipolar DAC convention).
#pragma once

#include <cstdint>

namespace hdrive::bridge {

/// One encoder channel: counts per metre (linear axes) or per radian (link), and its direction.
struct EncoderCalibration {
  double counts_per_unit = 1e6;  ///< [counts/m] or [counts/rad], > 0
  int sign = 1;                  ///< +1: counts grow with the machine axis, -1: against it
  double home = 0.0;             ///< position the axis has when homed [m or rad]
};

/// One amplifier in current mode: gain from input volts to motor amperes.
struct AmplifierCalibration {
  double gain = 1.0;  ///< [A/V], > 0
  int sign = 1;       ///< +1: positive volts push the motor in its axis' positive direction
};

/// The analogue output converter feeding the amplifiers (one setting for all channels).
struct DacCalibration {
  int bits = 16;          ///< resolution, 1..31
  double v_min = -10.0;   ///< [V] voltage of code 0
  double v_max = 10.0;    ///< [V] upper end of the range (code 2^bits would be here)
};

/// Position of an axis from its (unwrapped) count and the count captured at homing.
[[nodiscard]] double position_from_counts(const EncoderCalibration& c, std::int64_t counts,
                                          std::int64_t counts_at_home);

/// Counts an ideal encoder shows after moving `displacement` [m or rad] from a zero count of 0:
/// floor(sign * counts_per_unit * displacement), an edge counter's reading.
[[nodiscard]] std::int64_t counts_from_displacement(const EncoderCalibration& c, double displacement);

/// Amplifier input voltage that asks for `current` [A].
[[nodiscard]] double volts_from_current(const AmplifierCalibration& c, double current);
/// Motor current the amplifier delivers for input `volts` [V] (before its own limit).
[[nodiscard]] double current_from_volts(const AmplifierCalibration& c, double volts);

/// Width of one DAC step [V].
[[nodiscard]] double dac_lsb(const DacCalibration& c);
/// Largest code, 2^bits - 1.
[[nodiscard]] std::uint32_t dac_max_code(const DacCalibration& c);
/// Nearest code to `volts`, clamped to the range; a non-finite input gives the code nearest 0 V.
[[nodiscard]] std::uint32_t dac_code(const DacCalibration& c, double volts);
/// Output voltage of a code.
[[nodiscard]] double dac_volts(const DacCalibration& c, std::uint32_t code);

/// `current` limited to [-limit, limit] [A].
[[nodiscard]] double clamp_current(double current, double limit);

/// Extends a `bits`-wide wrapping counter reading `raw` to the 64-bit count nearest `previous`
/// (the last extended count): valid while the axis moves less than half the counter's range
/// between two reads. bits in 1..32.
[[nodiscard]] std::int64_t unwrap_counts(std::int64_t previous, std::uint32_t raw, int bits);

/// Digital wiring polarity: whether an input bit means "tripped" (active_low: 0 = tripped, as
/// normally-closed switches and fault lines read), and the output bit that drives `on`.
[[nodiscard]] constexpr bool input_active(unsigned bit, bool active_low) { return active_low ? bit == 0 : bit != 0; }
[[nodiscard]] constexpr unsigned output_bit(bool on, bool active_low) { return on != active_low ? 1u : 0u; }

}  // namespace hdrive::bridge
