#include "hdrive/nodes/command_gate.h"

namespace hdrive::nodes {

const char* to_string(CommandVerdict v) noexcept {
  switch (v) {
    case CommandVerdict::accepted: return "accepted";
    case CommandVerdict::foreign_writer: return "foreign_writer";
    case CommandVerdict::future: return "future";
    case CommandVerdict::stale: return "stale";
    case CommandVerdict::out_of_sequence: return "out_of_sequence";
    case CommandVerdict::tripped: return "tripped";
  }
  return "unknown";
}

CommandGate::CommandGate(const CommandGateConfig& config)
    : config_(config), lock_({config.lock_lapse, config.foreign_trip, config.foreign_gap}) {}

CommandVerdict CommandGate::check(const signals::CurrentCommand& c, const SenderId& from, std::uint64_t seq,
                                  double now) noexcept {
  const CommandVerdict v = judge(c, from, seq, now);
  ++counts_[static_cast<std::size_t>(v)];
  return v;
}

CommandVerdict CommandGate::judge(const signals::CurrentCommand& c, const SenderId& from, std::uint64_t seq,
                                  double now) noexcept {
  if (lock_.foreign(from, now)) return lock_.tripped() ? CommandVerdict::tripped : CommandVerdict::foreign_writer;
  if (lock_.tripped()) return CommandVerdict::tripped;
  if (c.measured_seq > seq) return CommandVerdict::future;
  if (seq - c.measured_seq > config_.max_age) return CommandVerdict::stale;
  // The servo's last word (amplifiers off, answering its last sample again) only lowers current.
  const bool last_word = lock_.locked() && !c.enable && has_measured_ && c.measured_seq == last_measured_;
  if (has_measured_ && c.measured_seq <= last_measured_ && !last_word) return CommandVerdict::out_of_sequence;
  if (lock_.locked() && has_last_ && c.seq <= last_seq_) return CommandVerdict::out_of_sequence;
  if (lock_.obey(from, now)) has_last_ = false;  // a new writer numbers its commands afresh
  has_last_ = true;
  last_seq_ = c.seq;
  has_measured_ = true;
  last_measured_ = c.measured_seq;
  return CommandVerdict::accepted;
}

void CommandGate::reset() noexcept { lock_.reset(); }

std::uint64_t CommandGate::refused() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < kCommandVerdicts; ++i) n += counts_[i];
  return n;
}

}  // namespace hdrive::nodes
