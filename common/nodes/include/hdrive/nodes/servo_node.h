// The low-level servo's per-sample logic (hdrive-servo and `hdrive simulate`), Figure 3.2.
// On each measured sample it runs the PI lead/lag loops for X, Y1, Y2 against the supervisor's
// set-point and returns the current command and telemetry.
//   - set-point enable = false: amplifiers off (enable = false, zero current).
//   - no valid, fresh set-point (none yet, valid = false, or older than `setpoint_timeout`
//     samples: a silent or dead supervisor): hold the position measured when holding began.
//   - no set-point ever received: amplifiers stay off (a servo alone never energises the rig).
//   - invalid measured sample (non-finite, or seq not increasing) or a missing one (the service
//     calls on_missing_sample() when its wait times out): enable = false, zero current, fault.
//     The fault clears on the next valid sample (a restarted source may count from 0 again);
//     if the last set-point still enables, the servo then holds where the plant is, bumplessly.
//   - plant source (MeasuredState.source): the servo follows one source at a time. A sample from
//     another source is adopted only while nothing drives (servo disabled and the set-point
//     disabling: the supervisor swaps sources in idle only); it then counts its own seq, so the servo resynchronises to it
//     without a fault. While driving, a sample from another source is invalid (fault, zero
//     current): a second source can never drive the loop.
// Feed-forward scale (servo.feed_forward_scale, live, [0, 1]): in mode vimfc the loops add
// scale x the set-point's current feed-forward (the IO-law currents, plus the axis compensation
// when the supervisor adds it) to their output; 1 is the full feed-forward (bit for bit the
// behaviour before the scale existed: x * 1.0 == x), 0 the servo loops alone. Mode ideal drives
// with the feed-forward itself and does not scale it.
// Mode `ideal` bypasses the filters: the set-point's current feed-forward goes straight to the
// amplifiers (the report's simulation without servo loops, "--controller ideal"), clipped to
// loop.current_limit like every other command (ClosedLoop gives the ideal servo a limit no IO-law
// current reaches, as it does the simulated amplifier).
#pragma once

#include <cstdint>
#include <optional>

#include "hdrive/control/servo_loop3.h"
#include "hdrive/signals/messages.h"
#include "hdrive/tuning/params.h"

namespace hdrive::nodes {

enum class ServoMode { vimfc, ideal };

/// Set-points whose current feed-forward exceeds this multiple of the current limit are refused
/// (held). The IO law legitimately asks ~16x the 5 A limit in the periodic experiment's first
/// sample (the report's "extraordinary large peak"); 20x leaves room for that.
inline constexpr double kFeedForwardLimitRatio = 20.0;

struct ServoNodeConfig {
  ServoLoop3Config loop{};
  ServoMode mode = ServoMode::vimfc;
  int setpoint_timeout = 20;  ///< samples after which a set-point is stale
  double feed_forward_scale = 1.0;  ///< share of the set-point's feed-forward added in mode vimfc, [0, 1]
  /// A set-point whose positions lie beyond this about the machine centre (|r_x|, |r_y|, the
  /// supervisor's own travel_limit, machine_coordinates.h) cannot come from a healthy supervisor:
  /// refused, the servo holds where the rig is (refusing_travel()). Mode vimfc only: the ideal
  /// mode never drives to the positions. [m]
  double travel_limit = 0.35;
  MachineGeometry geometry{};  ///< the machine centre the travel is measured from
};

struct ServoNodeOutput {
  signals::CurrentCommand command{};
  signals::ServoTelemetry telemetry{};
};

/// A servo parameter set prepared off the loop thread (validated, filters designed), for
/// ServoNode::apply at a cycle boundary. Trivially copyable: it goes through tuning::Mailbox.
struct ServoTuning {
  tuning::ParamValues values{};
  ServoDesign x{};
  ServoDesign y{};
};

/// The servo's parameters (tuning::servo_table) as `config` sets them.
[[nodiscard]] tuning::ParamValues servo_params(const ServoNodeConfig& config);
/// The validation context of a servo with `config` whose plant source's amplifiers stop at
/// `hardware_current_limit` [A].
[[nodiscard]] tuning::Context servo_context(const ServoNodeConfig& config, double hardware_current_limit);
/// Validates `request` against the values in force and designs the filters (off the loop: may
/// allocate). On a refusal `out` is untouched.
[[nodiscard]] tuning::Verdict prepare_servo_tuning(const ServoNodeConfig& config, const tuning::ParamValues& in_force,
                                                   std::span<const tuning::NamedValue> request,
                                                   const tuning::Context& context, ServoTuning& out);

class ServoNode {
 public:
  explicit ServoNode(const ServoNodeConfig& config);

  /// One measured sample and the most recent set-point, if any.
  [[nodiscard]] ServoNodeOutput on_sample(const signals::MeasuredState& measured,
                                          const signals::ServoSetpoint* setpoint);
  /// No sample arrived within the expected time.
  [[nodiscard]] ServoNodeOutput on_missing_sample();

  /// Takes a prepared parameter set at a cycle boundary (between two samples): the filters are
  /// retuned bumplessly (ServoFilter::retune), limit and timeout from the next sample on. No
  /// allocation, lock or throw. Every servo parameter is live, so this never refuses.
  /// `sample` and `t` stamp the answer: the first sample served with the new values and its time.
  tuning::Applied apply(const ServoTuning& tuning, std::uint64_t sample, double t) noexcept;
  /// The values in force.
  [[nodiscard]] const tuning::ParamValues& params() const { return params_; }
  [[nodiscard]] const ServoLoop3& loop() const { return loop_; }

  [[nodiscard]] bool faulted() const { return fault_; }
  [[nodiscard]] bool holding() const { return holding_; }
  /// The last sample's set-point was refused for lying outside the travel (the service reports
  /// the first of a run of them).
  [[nodiscard]] bool refusing_travel() const { return travel_refused_; }
  /// The plant source the servo follows (none before the first valid sample).
  [[nodiscard]] signals::PlantSource source() const { return source_.value_or(signals::PlantSource::none); }

 private:
  ServoNodeOutput zero_output(std::uint32_t status) const;
  /// After on_sample has set travel_refused_ for this `sp`.
  [[nodiscard]] bool setpoint_usable(const signals::MeasuredState& m,
                                     const signals::ServoSetpoint* sp) const;

  ServoNodeConfig config_;
  ServoLoop3 loop_;
  tuning::ParamValues params_;
  std::uint64_t cycle_ = 0;
  std::optional<std::uint64_t> last_measured_seq_;  // for the ordering check; reset by a fault
  std::uint64_t reported_seq_ = 0;                   // last valid sample, stamps fault outputs
  std::optional<signals::PlantSource> source_;  // the source followed
  double last_t_ = 0.0;
  bool fault_ = false;
  bool enabled_ = false;
  bool holding_ = false;
  bool travel_refused_ = false;
  MachinePosition hold_position_{};
  /// The set-point's positions lie within the travel (false for NaN).
  [[nodiscard]] bool within_travel(const signals::ServoSetpoint& sp) const;
};

}  // namespace hdrive::nodes
