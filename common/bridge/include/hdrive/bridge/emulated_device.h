// EmulatedDevice: a rig that answers at the electrical level, backed by a plant model
// (Rigid3Plant or Tilt4Plant through hdrive::Plant), so the whole bridge path (calibration, unit
// conversion, homing, limits, enable, watchdog) runs on it exactly as on the rig.
//
//   encoders: counts_i = counts_at_zero_i + floor(sign_i * counts_per_unit_i * position_i), with
//             position_i the plant's machine position (X, Y1, Y2 [m], link [rad]);
//   outputs:  the last DAC codes are held; during hold(T) the plant gets, per amplifier,
//             i = clamp(sign * gain * dac_volts(code), +-amplifier_current_limit) when enable is
//             high and that amplifier has no fault, else 0 (a real amplifier's output stage).
// Limit switches and amplifier faults trip only on request (set_limit_switch, set_amp_fault), and
// a failing card can be emulated (set_io_error). Per-sample calls neither allocate nor throw.
#pragma once

#include <memory>

#include "hdrive/bridge/bridge_config.h"
#include "hdrive/bridge/device.h"
#include "hdrive/model/plant.h"

namespace hdrive::bridge {

class EmulatedDevice final : public Device {
 public:
  /// The rig's true constants are config.encoders, .amplifiers, .dac and .emulated (the bridge
  /// normally runs with the same file, i.e. a perfect calibration). Throws DeviceError for a
  /// null plant; `config` must have passed validate().
  EmulatedDevice(std::unique_ptr<Plant> plant, const BridgeConfig& config);

  void open() override { open_ = true; }
  void close() noexcept override;
  [[nodiscard]] bool is_open() const override { return open_; }
  DeviceStatus read_encoders(EncoderCounts& counts) override;
  DeviceStatus read_inputs(DeviceInputs& inputs) override;
  DeviceStatus write_dac(const DacCodes& codes) override;
  DeviceStatus write_enable(bool enable) override;
  DeviceStatus hold(double period) override;

  // Test and demonstration hooks.
  void set_limit_switch(int index, bool tripped) { inputs_.limit[index] = tripped; }
  void set_amp_fault(int amplifier, bool faulted) { inputs_.amp_fault[amplifier] = faulted; }
  void set_io_error(bool failing) { io_error_ = failing; }

  /// The currents the amplifiers drive now, from the held codes, enable and faults [A].
  [[nodiscard]] MachineCurrents amplifier_currents() const;
  [[nodiscard]] const DacCodes& dac_codes() const { return codes_; }
  /// Voltage at DAC output `amplifier` [V].
  [[nodiscard]] double dac_output(int amplifier) const;
  [[nodiscard]] bool enable_line() const { return enable_; }
  [[nodiscard]] const Plant& plant() const { return *plant_; }
  [[nodiscard]] Plant& plant() { return *plant_; }

 private:
  [[nodiscard]] DeviceStatus status() const;

  std::unique_ptr<Plant> plant_;
  std::array<EncoderCalibration, kEncoders> encoders_;
  std::array<AmplifierCalibration, kAmplifiers> amplifiers_;
  DacCalibration dac_;
  EmulatedConfig emulated_;
  bool open_ = false;
  bool io_error_ = false;
  bool enable_ = false;
  DacCodes codes_{};
  DeviceInputs inputs_{};
};

}  // namespace hdrive::bridge
