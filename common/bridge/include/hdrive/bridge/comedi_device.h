// ComediDevice: a real DAQ card through Debian's libcomedi. Encoder counters, analogue outputs,
// digital inputs (limit switches, amplifier faults) and the amplifier-enable output at the
// subdevices and channels of ComediConfig. Counter readings are unwrapped to 64 bits
// (calibration.h unwrap_counts); digital polarity comes from the configuration.
//
// open() checks that the file opens as a comedi device and that every configured subdevice
// exists with the right type and enough channels, that the counters are counter_bits wide and
// that the DAC's maxdata matches dac.bits; each failure throws DeviceError naming the device file
// (e.g. "comedi /dev/comedi0: cannot open: No such file or directory"). It then drives zero volts
// and enable low. Per-sample calls are single comedi_data_read/write and comedi_dio_read/write
// instructions: no allocation, no exception; a failing call returns DeviceStatus::io_error.
#pragma once

#include "hdrive/bridge/bridge_config.h"
#include "hdrive/bridge/device.h"

namespace hdrive::bridge {

class ComediDevice final : public Device {
 public:
  /// Uses config.comedi and config.dac; `config` must have passed validate().
  explicit ComediDevice(const BridgeConfig& config);
  ~ComediDevice() override;
  ComediDevice(const ComediDevice&) = delete;
  ComediDevice& operator=(const ComediDevice&) = delete;

  void open() override;
  void close() noexcept override;
  [[nodiscard]] bool is_open() const override { return handle_ != nullptr; }
  DeviceStatus read_encoders(EncoderCounts& counts) override;
  DeviceStatus read_inputs(DeviceInputs& inputs) override;
  DeviceStatus write_dac(const DacCodes& codes) override;
  DeviceStatus write_enable(bool enable) override;
  DeviceStatus hold(double) override { return is_open() ? DeviceStatus::ok : DeviceStatus::not_open; }

 private:
  ComediConfig config_;
  DacCalibration dac_;
  void* handle_ = nullptr;  // comedi_t*, kept opaque so the header needs no comedilib.h
  EncoderCounts counts_{};
  bool counts_seeded_ = false;
};

}  // namespace hdrive::bridge
