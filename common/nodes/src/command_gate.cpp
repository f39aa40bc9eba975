#include "hdrive/nodes/command_gate.h"

#include <cmath>
#include <stdexcept>

namespace hdrive::nodes {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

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

CommandGate::CommandGate(const CommandGateConfig& config) : config_(config) {
  if (!positive(config.lock_lapse)) throw std::invalid_argument("command gate: lock_lapse must be > 0 s");
  if (!positive(config.foreign_trip)) throw std::invalid_argument("command gate: foreign_trip must be > 0 s");
  if (!positive(config.foreign_gap)) throw std::invalid_argument("command gate: foreign_gap must be > 0 s");
}

CommandVerdict CommandGate::check(const signals::CurrentCommand& c, const CommandSender& from, std::uint64_t seq,
                                  double now) noexcept {
  const CommandVerdict v = judge(c, from, seq, now);
  ++counts_[static_cast<std::size_t>(v)];
  return v;
}

CommandVerdict CommandGate::judge(const signals::CurrentCommand& c, const CommandSender& from, std::uint64_t seq,
                                  double now) noexcept {
  // A silent servo (killed, restarted) frees the lock; its watchdog has zeroed the currents.
  if (locked_ && now - last_obeyed_ > config_.lock_lapse) locked_ = false;
  if (locked_ && !(from == obeyed_)) {
    note_foreign(now);
    return tripped_ ? CommandVerdict::tripped : CommandVerdict::foreign_writer;
  }
  if (tripped_) return CommandVerdict::tripped;
  if (c.measured_seq > seq) return CommandVerdict::future;
  if (seq - c.measured_seq > config_.max_age) return CommandVerdict::stale;
  // The servo's last word (amplifiers off, answering its last sample again) only lowers current.
  const bool last_word = locked_ && !c.enable && has_measured_ && c.measured_seq == last_measured_;
  if (has_measured_ && c.measured_seq <= last_measured_ && !last_word) return CommandVerdict::out_of_sequence;
  if (locked_ && has_last_ && c.seq <= last_seq_) return CommandVerdict::out_of_sequence;
  if (!locked_) {
    locked_ = true;
    if (locks_ == 0 || !(from == obeyed_)) {
      ++locks_;
      has_last_ = false;  // a new writer numbers its commands afresh
    }
    obeyed_ = from;
  }
  has_last_ = true;
  last_seq_ = c.seq;
  has_measured_ = true;
  last_measured_ = c.measured_seq;
  last_obeyed_ = now;
  return CommandVerdict::accepted;
}

void CommandGate::note_foreign(double now) noexcept {
  if (!foreign_active_ || now - foreign_last_ >= config_.foreign_gap) {
    foreign_active_ = true;
    foreign_since_ = now;
  }
  foreign_last_ = now;
  if (now - foreign_since_ >= config_.foreign_trip) tripped_ = true;
}

void CommandGate::reset() noexcept {
  tripped_ = false;
  locked_ = false;
  foreign_active_ = false;
}

std::uint64_t CommandGate::refused() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < kCommandVerdicts; ++i) n += counts_[i];
  return n;
}

}  // namespace hdrive::nodes
