#include "hdrive/bridge/comedi_device.h"

#include <comedilib.h>

#include <algorithm>
#include <initializer_list>
#include <string>

namespace hdrive::bridge {

namespace {

comedi_t* dev(void* h) { return static_cast<comedi_t*>(h); }

unsigned u(int v) { return static_cast<unsigned>(v); }

}  // namespace

ComediDevice::ComediDevice(const BridgeConfig& config) : config_(config.comedi), dac_(config.dac) {}

ComediDevice::~ComediDevice() { close(); }

void ComediDevice::open() {
  if (handle_) return;
  const std::string name = "comedi " + config_.file + ": ";
  comedi_loglevel(0);  // our own message below says what failed
  comedi_t* d = comedi_open(config_.file.c_str());
  if (!d) {
    throw DeviceError(name + "cannot open: " + comedi_strerror(comedi_errno()) +
                      " (no DAQ card, driver not loaded, or no permission)");
  }
  handle_ = d;
  const auto fail = [&](const std::string& what) {
    close();
    throw DeviceError(name + what);
  };
  const auto check = [&](int subdevice, int channels_needed, int max_channel, const char* role,
                         std::initializer_list<int> types) {
    const int type = comedi_get_subdevice_type(d, u(subdevice));
    bool type_ok = false;
    for (int t : types) type_ok = type_ok || type == t;
    if (type < 0 || !type_ok) {
      fail(std::string(role) + " subdevice " + std::to_string(subdevice) + " missing or of the wrong type");
    }
    const int n = comedi_get_n_channels(d, u(subdevice));
    if (n < channels_needed || max_channel >= n) {
      fail(std::string(role) + " subdevice " + std::to_string(subdevice) + " has " + std::to_string(n) +
           " channels, channel " + std::to_string(max_channel) + " configured");
    }
  };
  const auto max_of = [](const auto& channels) {
    int m = 0;
    for (int c : channels) m = c > m ? c : m;
    return m;
  };
  check(config_.encoder_subdevice, kEncoders, max_of(config_.encoder_channels), "encoder", {COMEDI_SUBD_COUNTER});
  check(config_.dac_subdevice, kAmplifiers, max_of(config_.dac_channels), "analogue output", {COMEDI_SUBD_AO});
  const int max_input = std::max(max_of(config_.limit_channels), max_of(config_.fault_channels));
  check(config_.input_subdevice, 1, max_input, "digital input", {COMEDI_SUBD_DI, COMEDI_SUBD_DIO});
  check(config_.enable_subdevice, 1, config_.enable_channel, "enable output", {COMEDI_SUBD_DO, COMEDI_SUBD_DIO});

  const lsampl_t counter_max = comedi_get_maxdata(d, u(config_.encoder_subdevice), u(config_.encoder_channels[0]));
  const lsampl_t expected_counter = static_cast<lsampl_t>((std::uint64_t{1} << config_.counter_bits) - 1u);
  if (counter_max != expected_counter) {
    fail("encoder counters have maxdata " + std::to_string(counter_max) + ", counter_bits " +
         std::to_string(config_.counter_bits) + " expects " + std::to_string(expected_counter));
  }
  const lsampl_t dac_max = comedi_get_maxdata(d, u(config_.dac_subdevice), u(config_.dac_channels[0]));
  if (dac_max != dac_max_code(dac_)) {
    fail("analogue outputs have maxdata " + std::to_string(dac_max) + ", dac.bits " + std::to_string(dac_.bits) +
         " expects " + std::to_string(dac_max_code(dac_)));
  }
  if (comedi_get_subdevice_type(d, u(config_.input_subdevice)) == COMEDI_SUBD_DIO) {
    for (int c : config_.limit_channels) comedi_dio_config(d, u(config_.input_subdevice), u(c), COMEDI_INPUT);
    for (int c : config_.fault_channels) comedi_dio_config(d, u(config_.input_subdevice), u(c), COMEDI_INPUT);
  }
  if (comedi_get_subdevice_type(d, u(config_.enable_subdevice)) == COMEDI_SUBD_DIO &&
      comedi_dio_config(d, u(config_.enable_subdevice), u(config_.enable_channel), COMEDI_OUTPUT) < 0) {
    fail("cannot make enable channel an output");
  }
  const std::uint32_t zero = dac_code(dac_, 0.0);
  if (write_enable(false) != DeviceStatus::ok || write_dac({zero, zero, zero}) != DeviceStatus::ok) {
    fail(std::string("cannot drive the safe outputs: ") + comedi_strerror(comedi_errno()));
  }
  counts_seeded_ = false;
}

void ComediDevice::close() noexcept {
  if (!handle_) return;
  const std::uint32_t zero = dac_code(dac_, 0.0);
  (void)write_enable(false);
  (void)write_dac({zero, zero, zero});
  comedi_close(dev(handle_));
  handle_ = nullptr;
}

DeviceStatus ComediDevice::read_encoders(EncoderCounts& counts) {
  if (!handle_) return DeviceStatus::not_open;
  for (int i = 0; i < kEncoders; ++i) {
    lsampl_t raw = 0;
    if (comedi_data_read(dev(handle_), u(config_.encoder_subdevice), u(config_.encoder_channels[i]), 0, AREF_GROUND,
                         &raw) < 0) {
      return DeviceStatus::io_error;
    }
    // The first reading starts the 64-bit count at the raw value itself.
    counts_[i] = counts_seeded_ ? unwrap_counts(counts_[i], raw, config_.counter_bits) : static_cast<std::int64_t>(raw);
  }
  counts_seeded_ = true;
  counts = counts_;
  return DeviceStatus::ok;
}

DeviceStatus ComediDevice::read_inputs(DeviceInputs& inputs) {
  if (!handle_) return DeviceStatus::not_open;
  const auto read = [&](int channel, bool& tripped) {
    unsigned bit = 0;
    if (comedi_dio_read(dev(handle_), u(config_.input_subdevice), u(channel), &bit) < 0) return false;
    tripped = input_active(bit, config_.inputs_active_low);
    return true;
  };
  for (int i = 0; i < kLimitSwitches; ++i) {
    if (!read(config_.limit_channels[i], inputs.limit[i])) return DeviceStatus::io_error;
  }
  for (int i = 0; i < kAmplifiers; ++i) {
    if (!read(config_.fault_channels[i], inputs.amp_fault[i])) return DeviceStatus::io_error;
  }
  return DeviceStatus::ok;
}

DeviceStatus ComediDevice::write_dac(const DacCodes& codes) {
  if (!handle_) return DeviceStatus::not_open;
  DeviceStatus s = DeviceStatus::ok;
  for (int i = 0; i < kAmplifiers; ++i) {  // try every channel even if one fails
    if (comedi_data_write(dev(handle_), u(config_.dac_subdevice), u(config_.dac_channels[i]), u(config_.dac_range),
                          AREF_GROUND, codes[i]) < 0) {
      s = DeviceStatus::io_error;
    }
  }
  return s;
}

DeviceStatus ComediDevice::write_enable(bool enable) {
  if (!handle_) return DeviceStatus::not_open;
  const unsigned bit = output_bit(enable, config_.enable_active_low);
  return comedi_dio_write(dev(handle_), u(config_.enable_subdevice), u(config_.enable_channel), bit) < 0
             ? DeviceStatus::io_error
             : DeviceStatus::ok;
}

}  // namespace hdrive::bridge
