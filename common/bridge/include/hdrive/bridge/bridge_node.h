// BridgeNode: the hardware bridge's per-sample logic (hdrive-bridge wraps it with DDS). It plays
// the rig towards the other processes exactly as SimNode does: MeasuredState out (source =
// hardware), CurrentCommand in. Inside, a Device (comedi card or emulated rig) and calibration.h.
//
// Lifecycle (as ros2_control's hardware interface, signals::Lifecycle):
//   unconfigured --on_configure--> inactive --on_activate--> active --on_deactivate--> inactive
//   any --trip / on_error--> fault (latched) --reset--> inactive;  inactive --on_cleanup--> unconfigured
// Amplifiers are enabled only in `active`, while this bridge is the active plant source, and
// only after a valid command with enable = true; otherwise enable is low and every DAC holds the
// code nearest 0 V.
//
// Homing (explicit, in `inactive`): home() records the current counts so the measured positions
// equal the configured home positions. Before homing read() refuses: it returns not_homed with
// NaN positions and velocities, and on_activate() is refused.
//
// Safety, per sample and independent of every other process. A trip disables the amplifiers
// in the same sample (enable low, zero volts) and latches a BridgeFault until reset():
//   command_timeout:    no command for more than command_timeout_periods samples
//   late_command:       command.measured_seq older than max_command_age_periods samples
//                       (or newer than the last sample: not an answer to anything sent)
//   non_finite_command: a NaN or infinite current
//   over_limit_command: |current| > trip_current (below that, currents are clamped to
//                       +-current_limit)
//   foreign_writer:     (on_error, by the service's command gate) a writer other than the servo
//                       kept sending commands
//   limit_switch, amp_fault: the digital inputs;  position_limit: a measured X/Y1/Y2 outside the
//   soft limits;  skew_limit: |Y1 - Y2| > max_skew;  device_error: a failed card access.
// The command checks run in `active` only (elsewhere commands are ignored); the input checks trip
// in `active`; flags always report the inputs.
//
// MeasuredState.flags: amp_enabled (enable line high), amp_fault and limit_switch (inputs now;
// limit_switch also for a soft or skew limit), watchdog (the latched fault is one of the five
// command faults), inactive (this bridge is not the active plant source: no current applied).
// Velocities: velocity_estimator.h.
//
// Per-sample calls (read, command, write, hold_period) neither allocate nor throw; they return a
// status. The constructor (config check) and on_configure (device open) may throw.
#pragma once

#include <cstdint>

#include "hdrive/bridge/bridge_config.h"
#include "hdrive/bridge/device.h"
#include "hdrive/bridge/velocity_estimator.h"
#include "hdrive/model/types.h"
#include "hdrive/signals/messages.h"

namespace hdrive::bridge {

enum class BridgeFault : std::uint32_t {
  none = 0,
  command_timeout,
  late_command,
  non_finite_command,
  over_limit_command,
  limit_switch,
  amp_fault,
  position_limit,
  skew_limit,
  device_error,
  foreign_writer,  ///< on_error by the service: a foreign writer of current commands persisted (service/command_intake.h)
};

/// Stable lower-case name, e.g. "command_timeout".
[[nodiscard]] const char* to_string(BridgeFault f);
/// True for the five command faults reported through the watchdog flag.
[[nodiscard]] bool is_command_fault(BridgeFault f);

enum class BridgeStatus {
  ok,
  wrong_state,   ///< the call is not allowed in the current lifecycle state
  not_homed,     ///< read before home(), or on_activate() before home()
  inputs_tripped,///< reset() or on_activate() while a limit switch or amplifier fault is active
  device_error,  ///< a card access failed
  tripped,       ///< the call tripped a fault (see fault())
  ignored,       ///< a command outside `active`, or while not the active plant source
};

class BridgeNode {
 public:
  /// Checks `config` (throws BridgeConfigError). `device` must outlive the node.
  BridgeNode(Device& device, const BridgeConfig& config);

  // Lifecycle transitions (configuration time, not per sample).
  /// unconfigured -> inactive: opens the device (throws DeviceError naming it) and drives safe outputs.
  BridgeStatus on_configure();
  /// inactive -> active; requires home() and clear inputs. Amplifiers stay off until a command.
  BridgeStatus on_activate();
  /// active -> inactive: amplifiers off.
  BridgeStatus on_deactivate();
  /// inactive or fault -> unconfigured: safe outputs, device closed, homing forgotten.
  BridgeStatus on_cleanup();
  /// Any configured state -> fault with `why` latched (the first fault is kept). Outputs off now.
  void on_error(BridgeFault why);
  /// fault -> inactive when the inputs are clear; the latch is cleared and an explicit
  /// on_activate() is needed to run again.
  BridgeStatus reset();

  /// Records the encoder offsets so the measured positions equal the configured homes. inactive only.
  BridgeStatus home();
  /// Whether this bridge is the active plant source; when not, it applies no current and marks
  /// its samples `inactive` (going inactive drives the safe outputs at once). Becoming active
  /// restarts the command timeout.
  void set_source_active(bool active);

  // Per sample, in this order: read, command (when one arrived), write, hold_period.
  /// Reads the device and fills the sample (seq, t = seq * period, positions, velocities, flags).
  BridgeStatus read(signals::MeasuredState& out);
  /// Takes the latest command: checked, clamped, held until the next one.
  BridgeStatus command(const signals::CurrentCommand& c);
  /// Writes the DAC codes and enable line for this sample.
  BridgeStatus write();
  /// Lets the device hold the outputs one period (advances an emulated rig; no-op on a card).
  BridgeStatus hold_period();

  [[nodiscard]] signals::Lifecycle lifecycle() const { return lifecycle_; }
  [[nodiscard]] BridgeFault fault() const { return fault_; }
  [[nodiscard]] bool homed() const { return homed_; }
  [[nodiscard]] bool source_active() const { return source_active_; }
  [[nodiscard]] bool amplifiers_enabled() const { return enable_out_; }
  /// Currents last written, after clamping [A] (zero while disabled).
  [[nodiscard]] const MachineCurrents& output_currents() const { return out_currents_; }
  [[nodiscard]] const DacCodes& output_codes() const { return out_codes_; }
  /// seq of the last sample read() produced.
  [[nodiscard]] std::uint64_t seq() const { return seq_; }
  [[nodiscard]] const BridgeConfig& config() const { return config_; }

 private:
  void trip(BridgeFault why);
  void drive_safe_outputs();
  [[nodiscard]] bool inputs_clear();

  Device& device_;
  BridgeConfig config_;
  VelocityEstimator velocity_;
  signals::Lifecycle lifecycle_ = signals::Lifecycle::unconfigured;
  BridgeFault fault_ = BridgeFault::none;
  bool homed_ = false;
  bool source_active_ = true;
  EncoderCounts counts_at_home_{};
  EncoderCounts counts_{};
  DeviceInputs inputs_{};

  std::uint64_t seq_ = 0;
  bool sampled_ = false;              // read() has produced seq_
  std::uint64_t last_command_seq_ = 0;  // sample at which the last accepted command arrived
  bool has_command_ = false;
  bool command_enable_ = false;
  MachineCurrents command_currents_{};  // clamped

  bool enable_out_ = false;
  MachineCurrents out_currents_{};
  DacCodes out_codes_{};
  std::uint32_t zero_code_ = 0;
};

}  // namespace hdrive::bridge
