#include "hdrive/bridge/emulated_device.h"

namespace hdrive::bridge {

EmulatedDevice::EmulatedDevice(std::unique_ptr<Plant> plant, const BridgeConfig& config)
    : plant_(std::move(plant)),
      encoders_(config.encoders),
      amplifiers_(config.amplifiers),
      dac_(config.dac),
      emulated_(config.emulated) {
  if (!plant_) throw DeviceError("emulated device: no plant model");
  const std::uint32_t zero = dac_code(dac_, 0.0);
  codes_ = {zero, zero, zero};
}

void EmulatedDevice::close() noexcept {
  const std::uint32_t zero = dac_code(dac_, 0.0);
  codes_ = {zero, zero, zero};
  enable_ = false;
  open_ = false;
}

DeviceStatus EmulatedDevice::status() const {
  if (!open_) return DeviceStatus::not_open;
  return io_error_ ? DeviceStatus::io_error : DeviceStatus::ok;
}

DeviceStatus EmulatedDevice::read_encoders(EncoderCounts& counts) {
  const DeviceStatus s = status();
  if (s != DeviceStatus::ok) return s;
  const MachinePosition p = plant_->machine_position();
  const double position[kEncoders] = {p.x, p.y1, p.y2, p.theta};
  for (int i = 0; i < kEncoders; ++i) {
    counts[i] = emulated_.counts_at_zero[i] + counts_from_displacement(encoders_[i], position[i]);
  }
  return DeviceStatus::ok;
}

DeviceStatus EmulatedDevice::read_inputs(DeviceInputs& inputs) {
  const DeviceStatus s = status();
  if (s == DeviceStatus::ok) inputs = inputs_;
  return s;
}

DeviceStatus EmulatedDevice::write_dac(const DacCodes& codes) {
  const DeviceStatus s = status();
  if (s == DeviceStatus::ok) codes_ = codes;
  return s;
}

DeviceStatus EmulatedDevice::write_enable(bool enable) {
  const DeviceStatus s = status();
  if (s == DeviceStatus::ok) enable_ = enable;
  return s;
}

double EmulatedDevice::dac_output(int amplifier) const { return dac_volts(dac_, codes_[amplifier]); }

MachineCurrents EmulatedDevice::amplifier_currents() const {
  double i[kAmplifiers] = {};
  for (int a = 0; a < kAmplifiers; ++a) {
    if (enable_ && !inputs_.amp_fault[a]) {
      i[a] = clamp_current(current_from_volts(amplifiers_[a], dac_output(a)), emulated_.amplifier_current_limit);
    }
  }
  return MachineCurrents{i[amp_x], i[amp_y1], i[amp_y2]};
}

DeviceStatus EmulatedDevice::hold(double period) {
  // Time passes for the plant even while the emulated card fails its I/O calls.
  if (!open_) return DeviceStatus::not_open;
  return plant_->step(amplifier_currents(), period) == PlantStatus::ok ? DeviceStatus::ok : DeviceStatus::io_error;
}

}  // namespace hdrive::bridge
