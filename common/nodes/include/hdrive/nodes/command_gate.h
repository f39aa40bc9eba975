// CommandGate: which current commands a plant source (hdrive-sim, hdrive-bridge) obeys
// (docs/safety.md "Who may command the plant"). Without DDS Security any participant on the
// domain can write hdrive/current_command; the gate makes the plant obey one writer only:
//   - it locks on the first writer whose command answers a recent sample of this source, in
//     sequence (the servo, which answers every sample it is sent);
//   - it refuses, and counts, commands of any other writer (foreign_writer), answers to samples
//     not yet sent (future) or older than max_age samples (stale), and commands whose seq or
//     measured_seq does not advance (out_of_sequence), except the locked writer's disabling
//     command that answers its last sample again (the servo's last word when it stops);
//   - a foreign writer that keeps sending trips it (a run of foreign commands, each less than
//     foreign_gap after the one before, spanning foreign_trip): the plant source disables the
//     amplifiers until reset(). A single stray command is refused without a trip;
//   - the lock moves to another writer only after release() (the supervisor changed the plant
//     selection) or when the locked writer has been silent for lock_lapse (the servo died and
//     was restarted; the plant's own watchdog has zeroed the currents by then).
// Pure logic, no allocation or exceptions after construction; time comes from the caller.
#pragma once

#include <array>
#include <cstdint>

#include "hdrive/nodes/writer_lock.h"
#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

struct CommandGateConfig {
  std::uint64_t max_age = 10;   ///< [samples] an answer to an older sample is stale
  double lock_lapse = 5e-3;     ///< [s] locked writer silent this long: another may take its place; > 0
  double foreign_trip = 0.05;   ///< [s] a run of foreign commands this long trips; > 0
  double foreign_gap = 0.25;    ///< [s] foreign commands closer than this form one run; > 0
};

enum class CommandVerdict : std::uint8_t {
  accepted = 0,
  foreign_writer,   ///< not the writer this source obeys
  future,           ///< answers a sample this source has not published yet
  stale,            ///< answers a sample more than max_age samples old
  out_of_sequence,  ///< seq or measured_seq repeats or runs backwards
  tripped,          ///< the gate has tripped: nothing is obeyed until reset()
};
inline constexpr std::size_t kCommandVerdicts = 6;

/// Stable lower-case name, e.g. "foreign_writer".
[[nodiscard]] const char* to_string(CommandVerdict v) noexcept;

class CommandGate {
 public:
  /// Throws std::invalid_argument for an invalid configuration.
  explicit CommandGate(const CommandGateConfig& config);

  /// Whether to obey `c`, sent by `from`, at time `now` [s], while `seq` is the newest sample
  /// this source has published. Every call is counted by its verdict.
  CommandVerdict check(const signals::CurrentCommand& c, const SenderId& from, std::uint64_t seq, double now) noexcept;

  /// The supervisor changed the plant selection: the next valid writer is locked afresh.
  void release() noexcept { lock_.release(); }
  /// Clears a trip (and the lock: the servo is locked again by its next valid command).
  void reset() noexcept;

  [[nodiscard]] bool tripped() const noexcept { return lock_.tripped(); }
  [[nodiscard]] bool locked() const noexcept { return lock_.locked(); }
  [[nodiscard]] const SenderId& obeyed() const noexcept { return lock_.obeyed(); }
  /// How many writers were obeyed in turn (1 in a run without restarts of the servo; the same
  /// writer locked again after a lapse is not counted again).
  [[nodiscard]] std::uint64_t locks() const noexcept { return lock_.writers(); }
  [[nodiscard]] std::uint64_t count(CommandVerdict v) const noexcept { return counts_[static_cast<std::size_t>(v)]; }
  /// Every verdict but accepted.
  [[nodiscard]] std::uint64_t refused() const noexcept;

 private:
  CommandVerdict judge(const signals::CurrentCommand& c, const SenderId& from, std::uint64_t seq, double now) noexcept;

  CommandGateConfig config_;
  WriterLock lock_;
  bool has_last_ = false;
  std::uint64_t last_seq_ = 0;      // the locked writer's last accepted seq
  bool has_measured_ = false;
  std::uint64_t last_measured_ = 0; // the last accepted measured_seq (kept across locks)
  std::array<std::uint64_t, kCommandVerdicts> counts_{};
};

}  // namespace hdrive::nodes
