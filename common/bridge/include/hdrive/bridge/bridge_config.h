// The bridge's configuration: the `bridge:` section of a YAML file (deploy/bridge-*.yaml), parsed
// with yaml-cpp and checked at start-up. Configuration time only: every function here may throw
// BridgeConfigError, whose message names the file, the key (dotted path) and what is wrong, e.g.
//   deploy/bridge-comedi.yaml: key 'bridge.safety.current_limit': must be > 0, got -1
// Layout, units and bounds are in docs/bridge.md; every key listed there is required except the
// ones it marks optional, and an unknown key is an error (a typo must not silently fall back).
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "hdrive/bridge/calibration.h"
#include "hdrive/config/error.h"
#include "hdrive/config/reader.h"
#include "hdrive/bridge/device.h"

namespace hdrive::bridge {

/// hdrive's one configuration error, its key quoted ("<file>: key 'bridge.period': ...").
using BridgeConfigError = config::Error;

enum class DeviceKind { comedi, emulated };

/// Where the signals are on a comedi card (subdevice and channel numbers).
struct ComediConfig {
  std::string file = "/dev/comedi0";
  int encoder_subdevice = 0;                       ///< counter subdevice
  std::array<int, kEncoders> encoder_channels{0, 1, 2, 3};
  int counter_bits = 32;                           ///< counter width, 1..32 (unwrapped to 64 bits)
  int dac_subdevice = 1;                           ///< analogue output subdevice
  std::array<int, kAmplifiers> dac_channels{0, 1, 2};
  int dac_range = 0;                               ///< comedi range index matching dac.v_min..v_max
  int input_subdevice = 2;                         ///< digital input (or DIO) subdevice
  std::array<int, kLimitSwitches> limit_channels{0, 1, 2, 3, 4, 5};
  std::array<int, kAmplifiers> fault_channels{6, 7, 8};
  bool inputs_active_low = true;                   ///< a tripped switch or fault reads 0
  int enable_subdevice = 3;                        ///< digital output (or DIO) subdevice
  int enable_channel = 0;
  bool enable_active_low = false;
};

/// The electrical truth of the emulated rig.
struct EmulatedConfig {
  std::string plant = "rigid3";            ///< rigid3 | tilt4 (the service builds the Plant)
  std::string params;                      ///< optional plant parameter file (sim/params/*.yaml)
  EncoderCounts counts_at_zero{};          ///< counts shown at machine position 0 (homing removes them)
  double amplifier_current_limit = 10.0;   ///< the amplifiers' own saturation [A], > 0
  int substeps = 1;                        ///< RK4 sub-steps per period, >= 1
};

struct SafetyConfig {
  double current_limit = 5.0;          ///< commands are clamped to +-this [A], > 0
  double trip_current = 7.5;           ///< a command beyond +-this trips [A], >= current_limit
  int command_timeout_periods = 10;    ///< no command for more periods than this trips, >= 1
  int max_command_age_periods = 4;     ///< a command answering an older sample trips, >= 0
  std::array<double, kAmplifiers> position_min{0.0, 0.0, 0.0};  ///< soft limits [m], X, Y1, Y2
  std::array<double, kAmplifiers> position_max{0.6, 1.0, 1.0};
  double max_skew = 0.01;              ///< |Y1 - Y2| beyond this trips [m], > 0
};

struct BridgeConfig {
  DeviceKind device = DeviceKind::emulated;
  double period = 5e-4;                ///< sample period [s], > 0
  double velocity_cutoff = 200.0;      ///< velocity filter corner [Hz], > 0 and < 1/(2 period)
  std::array<EncoderCalibration, kEncoders> encoders{};
  std::array<AmplifierCalibration, kAmplifiers> amplifiers{};
  DacCalibration dac{};
  SafetyConfig safety{};
  ComediConfig comedi{};               ///< required when device is comedi
  EmulatedConfig emulated{};           ///< required when device is emulated
};

/// The keys of the `bridge:` section (the reader's table; docs/bridge.md prints it).
[[nodiscard]] config::Table bridge_keys() noexcept;

/// Read and check the `bridge:` section of a YAML file.
[[nodiscard]] BridgeConfig load_bridge_config(const std::string& path);
/// Parse YAML text (a document with a `bridge:` section); `source` names it in messages.
[[nodiscard]] BridgeConfig parse_bridge_config(const std::string& yaml, const std::string& source);
/// The value checks of docs/bridge.md, for configurations built in code.
void validate(const BridgeConfig& c, const std::string& source);

}  // namespace hdrive::bridge
