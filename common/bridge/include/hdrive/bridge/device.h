// The bridge's device interface: what a DAQ card and its amplifiers offer at the electrical level.
// Counts in (X, Y1, Y2, link encoders), DAC codes out (X, Y1, Y2 amplifier set-points), one
// amplifier-enable output, limit-switch and amplifier-fault inputs. Two drivers implement it:
// ComediDevice (a real card through libcomedi) and EmulatedDevice (a plant model behind the same
// electrical behaviour). BridgeNode does every unit conversion and every safety decision; a
// device only moves numbers.
//
// open() and close() are configuration-time calls (open may throw DeviceError, whose message
// names the device); every other call is per sample: no allocation, no exception, a status back.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

namespace hdrive::bridge {

/// Encoder channels, in this order everywhere.
enum Encoder : int { enc_x = 0, enc_y1 = 1, enc_y2 = 2, enc_link = 3 };
inline constexpr int kEncoders = 4;
/// Amplifier channels, in this order everywhere.
enum Amplifier : int { amp_x = 0, amp_y1 = 1, amp_y2 = 2 };
inline constexpr int kAmplifiers = 3;
/// Limit switches: the negative and the positive end of each motor axis, index 2 * amplifier + end.
inline constexpr int kLimitSwitches = 6;

/// Unwrapped encoder counts (64-bit: a driver extends a narrower hardware counter).
using EncoderCounts = std::array<std::int64_t, kEncoders>;
/// Raw DAC codes of the amplifier set-points (see calibration.h for their voltage).
using DacCodes = std::array<std::uint32_t, kAmplifiers>;

/// Digital inputs, already in "true = tripped" sense (a driver applies the wiring's polarity).
struct DeviceInputs {
  std::array<bool, kLimitSwitches> limit{};  ///< limit[2 * axis + 0] negative end, + 1 positive end
  std::array<bool, kAmplifiers> amp_fault{};
};

enum class DeviceStatus { ok, not_open, io_error };

class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Device {
 public:
  virtual ~Device() = default;
  /// Opens and checks the hardware; throws DeviceError naming the device and the problem.
  virtual void open() = 0;
  /// Drives zero-volt codes and enable low, then releases the hardware. Safe to call twice.
  virtual void close() noexcept = 0;
  [[nodiscard]] virtual bool is_open() const = 0;

  virtual DeviceStatus read_encoders(EncoderCounts& counts) = 0;
  virtual DeviceStatus read_inputs(DeviceInputs& inputs) = 0;
  virtual DeviceStatus write_dac(const DacCodes& codes) = 0;
  virtual DeviceStatus write_enable(bool enable) = 0;

  /// The outputs just written are held for one sample period [s] before the next read. Real
  /// hardware: nothing to do (time passes in the loop's sleep); EmulatedDevice: advances its plant.
  virtual DeviceStatus hold(double period) = 0;
};

}  // namespace hdrive::bridge
