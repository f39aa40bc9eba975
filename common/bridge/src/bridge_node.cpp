#include "hdrive/bridge/bridge_node.h"

#include <cmath>
#include <limits>

namespace hdrive::bridge {

using signals::Lifecycle;

const char* to_string(BridgeFault f) {
  switch (f) {
    case BridgeFault::none: return "none";
    case BridgeFault::command_timeout: return "command_timeout";
    case BridgeFault::late_command: return "late_command";
    case BridgeFault::non_finite_command: return "non_finite_command";
    case BridgeFault::over_limit_command: return "over_limit_command";
    case BridgeFault::limit_switch: return "limit_switch";
    case BridgeFault::amp_fault: return "amp_fault";
    case BridgeFault::position_limit: return "position_limit";
    case BridgeFault::skew_limit: return "skew_limit";
    case BridgeFault::device_error: return "device_error";
    case BridgeFault::foreign_writer: return "foreign_writer";
  }
  return "unknown";
}

bool is_command_fault(BridgeFault f) {
  return f == BridgeFault::command_timeout || f == BridgeFault::late_command ||
         f == BridgeFault::non_finite_command || f == BridgeFault::over_limit_command || f == BridgeFault::foreign_writer;
}

namespace {

bool any(const auto& bits) {
  for (bool b : bits) {
    if (b) return true;
  }
  return false;
}

}  // namespace

BridgeNode::BridgeNode(Device& device, const BridgeConfig& config)
    : device_(device), config_(config), velocity_(config.period, config.velocity_cutoff) {
  validate(config_, "BridgeNode configuration");
  zero_code_ = dac_code(config_.dac, 0.0);
  out_codes_ = {zero_code_, zero_code_, zero_code_};
}

// ---- lifecycle -------------------------------------------------------------------------------

BridgeStatus BridgeNode::on_configure() {
  if (lifecycle_ != Lifecycle::unconfigured) return BridgeStatus::wrong_state;
  device_.open();  // throws DeviceError naming the device
  drive_safe_outputs();
  lifecycle_ = Lifecycle::inactive;
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::on_activate() {
  if (lifecycle_ != Lifecycle::inactive) return BridgeStatus::wrong_state;
  if (!homed_) return BridgeStatus::not_homed;
  if (!inputs_clear()) return BridgeStatus::inputs_tripped;
  has_command_ = false;
  command_enable_ = false;
  command_currents_ = {};
  last_command_seq_ = seq_;
  lifecycle_ = Lifecycle::active;
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::on_deactivate() {
  if (lifecycle_ != Lifecycle::active) return BridgeStatus::wrong_state;
  lifecycle_ = Lifecycle::inactive;
  drive_safe_outputs();
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::on_cleanup() {
  if (lifecycle_ != Lifecycle::inactive && lifecycle_ != Lifecycle::fault) return BridgeStatus::wrong_state;
  drive_safe_outputs();
  device_.close();
  homed_ = false;
  fault_ = BridgeFault::none;
  lifecycle_ = Lifecycle::unconfigured;
  return BridgeStatus::ok;
}

void BridgeNode::on_error(BridgeFault why) { trip(why); }

BridgeStatus BridgeNode::reset() {
  if (lifecycle_ != Lifecycle::fault) return BridgeStatus::wrong_state;
  if (!inputs_clear()) return BridgeStatus::inputs_tripped;
  fault_ = BridgeFault::none;
  has_command_ = false;
  command_enable_ = false;
  command_currents_ = {};
  lifecycle_ = Lifecycle::inactive;
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::home() {
  if (lifecycle_ != Lifecycle::inactive) return BridgeStatus::wrong_state;
  EncoderCounts counts{};
  if (device_.read_encoders(counts) != DeviceStatus::ok) return BridgeStatus::device_error;
  counts_at_home_ = counts;
  counts_ = counts;
  homed_ = true;
  velocity_.reset();
  return BridgeStatus::ok;
}

void BridgeNode::set_source_active(bool active) {
  if (active && !source_active_) {
    has_command_ = false;
    command_enable_ = false;
    command_currents_ = {};
    last_command_seq_ = seq_;
  }
  source_active_ = active;
  if (!active && lifecycle_ != Lifecycle::unconfigured) drive_safe_outputs();  // no current from now on
}

// ---- per sample ------------------------------------------------------------------------------

void BridgeNode::trip(BridgeFault why) {
  if (lifecycle_ == Lifecycle::unconfigured) return;
  if (fault_ == BridgeFault::none) fault_ = why;
  lifecycle_ = Lifecycle::fault;
  has_command_ = false;
  command_enable_ = false;
  command_currents_ = {};
  drive_safe_outputs();
}

void BridgeNode::drive_safe_outputs() {
  // Enable low first, then zero volts: the amplifiers never see a set-point while enabled here.
  enable_out_ = false;
  out_currents_ = {};
  out_codes_ = {zero_code_, zero_code_, zero_code_};
  (void)device_.write_enable(false);
  (void)device_.write_dac(out_codes_);
}

bool BridgeNode::inputs_clear() {
  if (device_.read_inputs(inputs_) != DeviceStatus::ok) return false;
  return !any(inputs_.limit) && !any(inputs_.amp_fault);
}

BridgeStatus BridgeNode::read(signals::MeasuredState& out) {
  if (lifecycle_ == Lifecycle::unconfigured) return BridgeStatus::wrong_state;
  seq_ = sampled_ ? seq_ + 1 : 0;
  sampled_ = true;
  const bool active = lifecycle_ == Lifecycle::active;

  out = signals::MeasuredState{};
  out.seq = seq_;
  out.t = static_cast<double>(seq_) * config_.period;
  out.source = signals::PlantSource::hardware;

  BridgeStatus status = BridgeStatus::ok;
  const bool inputs_ok = device_.read_inputs(inputs_) == DeviceStatus::ok;
  const bool counts_ok = device_.read_encoders(counts_) == DeviceStatus::ok;
  if (!inputs_ok || !counts_ok) {
    if (active) trip(BridgeFault::device_error);
    status = BridgeStatus::device_error;
  }

  bool limit = any(inputs_.limit);
  const bool amp_fault = any(inputs_.amp_fault);

  VelocityEstimator::Values position{};
  for (int i = 0; i < kEncoders; ++i) position[i] = position_from_counts(config_.encoders[i], counts_[i], counts_at_home_[i]);
  BridgeFault soft = BridgeFault::none;
  if (homed_ && counts_ok) {
    for (int a = 0; a < kAmplifiers; ++a) {
      if (position[a] < config_.safety.position_min[a] || position[a] > config_.safety.position_max[a]) {
        soft = BridgeFault::position_limit;
      }
    }
    if (std::abs(position[enc_y1] - position[enc_y2]) > config_.safety.max_skew) soft = BridgeFault::skew_limit;
  }
  limit = limit || soft != BridgeFault::none;

  if (lifecycle_ == Lifecycle::active) {
    if (any(inputs_.limit)) {
      trip(BridgeFault::limit_switch);
    } else if (amp_fault) {
      trip(BridgeFault::amp_fault);
    } else if (soft != BridgeFault::none) {
      trip(soft);
    } else if (source_active_ &&
               seq_ - last_command_seq_ > static_cast<std::uint64_t>(config_.safety.command_timeout_periods)) {
      trip(BridgeFault::command_timeout);
    }
    if (lifecycle_ == Lifecycle::fault && status == BridgeStatus::ok) status = BridgeStatus::tripped;
  }

  using namespace signals::flags;
  out.flags = (enable_out_ ? amp_enabled : 0u) | (amp_fault ? signals::flags::amp_fault : 0u) |
              (limit ? limit_switch : 0u) | (is_command_fault(fault_) ? watchdog : 0u) |
              (source_active_ ? 0u : inactive);

  if (!homed_) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    out.x = out.y1 = out.y2 = out.theta = nan;
    out.x_dot = out.y1_dot = out.y2_dot = out.theta_dot = nan;
    return status == BridgeStatus::ok ? BridgeStatus::not_homed : status;
  }
  const VelocityEstimator::Values& v = velocity_.update(position);
  out.x = position[enc_x];
  out.y1 = position[enc_y1];
  out.y2 = position[enc_y2];
  out.theta = position[enc_link];
  out.x_dot = v[enc_x];
  out.y1_dot = v[enc_y1];
  out.y2_dot = v[enc_y2];
  out.theta_dot = v[enc_link];
  return status;
}

BridgeStatus BridgeNode::command(const signals::CurrentCommand& c) {
  if (lifecycle_ != Lifecycle::active || !source_active_ || !sampled_) return BridgeStatus::ignored;
  const double i[kAmplifiers] = {c.i_x, c.i_y1, c.i_y2};
  BridgeFault why = BridgeFault::none;
  for (double v : i) {
    if (!std::isfinite(v)) {
      why = BridgeFault::non_finite_command;
    } else if (std::abs(v) > config_.safety.trip_current && why == BridgeFault::none) {
      why = BridgeFault::over_limit_command;
    }
  }
  if (why == BridgeFault::none &&
      (c.measured_seq > seq_ ||
       seq_ - c.measured_seq > static_cast<std::uint64_t>(config_.safety.max_command_age_periods))) {
    why = BridgeFault::late_command;
  }
  if (why != BridgeFault::none) {
    trip(why);
    return BridgeStatus::tripped;
  }
  const double limit = config_.safety.current_limit;
  command_currents_ = {clamp_current(c.i_x, limit), clamp_current(c.i_y1, limit), clamp_current(c.i_y2, limit)};
  command_enable_ = c.enable;
  has_command_ = true;
  last_command_seq_ = seq_;
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::write() {
  if (lifecycle_ == Lifecycle::unconfigured) return BridgeStatus::wrong_state;
  const bool enable = lifecycle_ == Lifecycle::active && source_active_ && has_command_ && command_enable_;
  if (!enable) {
    drive_safe_outputs();
    return BridgeStatus::ok;
  }
  out_currents_ = command_currents_;
  const double i[kAmplifiers] = {out_currents_.i_x, out_currents_.i_y1, out_currents_.i_y2};
  for (int a = 0; a < kAmplifiers; ++a) out_codes_[a] = dac_code(config_.dac, volts_from_current(config_.amplifiers[a], i[a]));
  // Set-points first, then enable: the amplifiers never start from a stale voltage.
  if (device_.write_dac(out_codes_) != DeviceStatus::ok || device_.write_enable(true) != DeviceStatus::ok) {
    trip(BridgeFault::device_error);
    return BridgeStatus::device_error;
  }
  enable_out_ = true;
  return BridgeStatus::ok;
}

BridgeStatus BridgeNode::hold_period() {
  if (lifecycle_ == Lifecycle::unconfigured) return BridgeStatus::wrong_state;
  return device_.hold(config_.period) == DeviceStatus::ok ? BridgeStatus::ok : BridgeStatus::device_error;
}

}  // namespace hdrive::bridge
