// The decimated viewer stream (hdrive/telemetry): combines the per-cycle topics into one
// Telemetry sample every 1/rate seconds of the source clock. Pure logic, no middleware: hdrive-telemetry
// (services/telemetry) feeds it what it takes and publishes what it returns.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

class TelemetryCombiner {
 public:
  /// `rate` [Hz] of the output in source time (t of hdrive/measured_state), > 0. `with_supervisor`
  /// and `with_servo`: the graph lists them, so their part of a sample is waited for.
  /// Throws std::invalid_argument for a rate that is not finite and positive.
  TelemetryCombiner(double rate, bool with_supervisor, bool with_servo);

  /// A measured sample. Returns a sample to publish when a pending one must go out first (its
  /// parts did not all arrive before the next decimation instant: it carries the newest parts).
  [[nodiscard]] std::optional<signals::Telemetry> on_measured(const signals::MeasuredState& m) noexcept;
  void on_supervisor(const signals::SupervisorTelemetry& s) noexcept;
  void on_servo(const signals::ServoTelemetry& s) noexcept;
  /// The pending sample once every expected part of its measured sample arrived.
  [[nodiscard]] std::optional<signals::Telemetry> take_complete() noexcept;

  [[nodiscard]] double period() const noexcept { return period_; }
  /// Live retune (issue 13, validated by tuning::telemetry_table): the decimation instant already
  /// due stays, the ones after it follow at the new rate [Hz] (finite, > 0).
  void set_rate(double rate) noexcept;

 private:
  void fill_supervisor(const signals::SupervisorTelemetry& s) noexcept;
  void fill_servo(const signals::ServoTelemetry& s) noexcept;
  [[nodiscard]] signals::Telemetry release() noexcept;

  double period_;
  bool with_supervisor_, with_servo_;
  bool started_ = false;
  std::uint64_t next_k_ = 0;       ///< next decimation instant is t0_ + next_k_ * period_
  double t0_ = 0.0;
  std::uint64_t seq_ = 0;
  bool pending_ = false, have_supervisor_ = false, have_servo_ = false;
  signals::Telemetry sample_{};
  /// Recent parts by measured_seq % kParts, so a sample gets the parts of its own measured
  /// sample even when the service took a batch and newer parts are already in.
  static constexpr std::size_t kParts = 256;
  std::array<signals::SupervisorTelemetry, kParts> supervisor_{};
  std::array<signals::ServoTelemetry, kParts> servo_{};
  bool seen_supervisor_ = false, seen_servo_ = false;
  std::uint64_t newest_supervisor_ = 0, newest_servo_ = 0;
};

}  // namespace hdrive::nodes
