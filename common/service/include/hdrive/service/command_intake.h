// CommandIntake: a plant source's hdrive/current_command reader behind its CommandGate
// (nodes/command_gate.h, docs/safety.md "Who may command the plant"), shared by hdrive-sim and
// hdrive-bridge: each command taken is judged with the writer the transport names, refusals are
// counted and reported as events (the first of each kind, then at most one per second per
// kind), a trip and a new lock are reported once, and stop() prints the tally.
// Per-sample calls neither allocate nor throw.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>

#include "hdrive/nodes/command_gate.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/refusal_report.h"
#include "hdrive/service/sender.h"
#include "hdrive/service/status_reporter.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/signals/messages.h"
#include "hdrive/transport/status.h"

namespace hdrive::service {

/// Event codes of the command intake (signals/event_codes.h): a refusal is 300 + its verdict.
inline constexpr std::uint32_t kCommandRefusedEvent = 300;
static_assert(kCommandRefusedEvent + static_cast<std::uint32_t>(nodes::CommandVerdict::foreign_writer) ==
              signals::code(signals::EventCode::command_refused_foreign_writer));
static_assert(kCommandRefusedEvent + static_cast<std::uint32_t>(nodes::CommandVerdict::tripped) ==
              signals::code(signals::EventCode::command_refused_tripped));
inline constexpr std::uint32_t kCommandGateTripped = signals::code(signals::EventCode::command_gate_tripped);   ///< also the status fault code while tripped
inline constexpr std::uint32_t kCommandWriterLocked = signals::code(signals::EventCode::command_writer_locked);  ///< commands obeyed from a new writer


/// The gate's configuration for a plant source of sample period `period` that obeys answers at
/// most `max_age` samples old and whose own watchdog acts after `watchdog_periods` samples
/// without a command: the servo's lock lapses only once the watchdog has acted.
[[nodiscard]] nodes::CommandGateConfig command_gate_config(double period, int max_age, int watchdog_periods);

class CommandIntake {
 public:
  CommandIntake(const nodes::CommandGateConfig& config, StatusReporter& status, const char* who);

  /// Takes every pending command: obey(const CurrentCommand&) for each the gate accepts, oldest
  /// first. `seq`: the newest sample this source published; `now` [s] monotonic; `t` [s] the
  /// sample time stamped on events.
  template <typename F>
  void take(Subscriber<signals::CurrentCommand>& commands, std::uint64_t seq, double now, double t, F&& obey) noexcept {
    commands.take_each_from([&](const signals::CurrentCommand& c, const transport::WriterId& from) {
      const nodes::CommandVerdict v = gate_.check(c, sender_of(from), seq, now);
      if (v == nodes::CommandVerdict::accepted) {
        obey(c);
      } else {
        note_refusal(v, now, t);
      }
    });
    after_take(t);
  }
  /// Drops every pending command unjudged (the source is inactive: nothing is answered);
  /// returns how many.
  std::size_t drain(Subscriber<signals::CurrentCommand>& commands) noexcept {
    return commands.take_each([](const signals::CurrentCommand&) {});
  }

  [[nodiscard]] bool tripped() const noexcept { return gate_.tripped(); }
  /// Clears a trip (operator reset): the servo is locked again by its next valid command.
  void reset(double t) noexcept;
  /// A new plant selection: the next valid writer is locked afresh.
  void release() noexcept { gate_.release(); }
  [[nodiscard]] const nodes::CommandGate& gate() const noexcept { return gate_; }
  /// One line with every verdict's count, to `out`.
  void print_tally(std::FILE* out) const;

 private:
  void note_refusal(nodes::CommandVerdict v, double now, double t) noexcept;
  void after_take(double t) noexcept;

  nodes::CommandGate gate_;
  StatusReporter& status_;
  const char* who_;
  std::array<RefusalReport, nodes::kCommandVerdicts> reports_{};
  bool trip_reported_ = false;
  std::uint64_t locks_reported_ = 0;
};

}  // namespace hdrive::service
