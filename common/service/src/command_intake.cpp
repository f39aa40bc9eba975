#include "hdrive/service/command_intake.h"

namespace hdrive::service {

namespace {

const char* refusal_message(nodes::CommandVerdict v) {
  switch (v) {
    case nodes::CommandVerdict::foreign_writer:
      return "current command refused: from a writer other than the servo this plant source obeys";
    case nodes::CommandVerdict::future:
      return "current command refused: it answers a sample this plant source has not published";
    case nodes::CommandVerdict::stale:
      return "current command refused: it answers a sample older than the watchdog";
    case nodes::CommandVerdict::out_of_sequence:
      return "current command refused: its seq or measured_seq repeats or runs backwards";
    case nodes::CommandVerdict::tripped:
      return "current command refused: the command gate is tripped (send reset)";
    case nodes::CommandVerdict::accepted: break;
  }
  return "current command refused";
}

}  // namespace

nodes::CommandGateConfig command_gate_config(double period, int max_age, int watchdog_periods) {
  nodes::CommandGateConfig c;
  c.max_age = static_cast<std::uint64_t>(max_age < 0 ? 0 : max_age);
  c.lock_lapse = static_cast<double>(watchdog_periods < 1 ? 1 : watchdog_periods) * period;
  return c;
}

CommandIntake::CommandIntake(const nodes::CommandGateConfig& config, StatusReporter& status, const char* who)
    : gate_(config), status_(status), who_(who) {}

void CommandIntake::note_refusal(nodes::CommandVerdict v, double now, double t) noexcept {
  if (!reports_[static_cast<std::size_t>(v)].refused(now)) return;
  status_.post_event(signals::Severity::warning, kCommandRefusedEvent + static_cast<std::uint32_t>(v), refusal_message(v), t);
}

void CommandIntake::after_take(double t) noexcept {
  if (gate_.tripped() && !trip_reported_) {
    trip_reported_ = true;
    const char* text = "foreign writer of hdrive/current_command persists: amplifiers disabled (send reset)";
    status_.post_event(signals::Severity::error, kCommandGateTripped, text, t);
    status_.set_fault(kCommandGateTripped, text);
  }
  if (gate_.locks() > locks_reported_) {
    if (locks_reported_ > 0) {
      status_.post_event(signals::Severity::warning, kCommandWriterLocked,
                         "current commands obeyed from a new writer (the servo's previous writer fell silent)", t);
    }
    locks_reported_ = gate_.locks();
  }
}

void CommandIntake::reset(double t) noexcept {
  if (!gate_.tripped()) return;
  gate_.reset();
  trip_reported_ = false;
  status_.set_fault(0, "command gate reset");
  status_.post_event(signals::Severity::info, signals::code(signals::EventCode::command_gate_reset), "command gate reset: the servo's next valid command is obeyed", t);
}

void CommandIntake::print_tally(std::FILE* out) const {
  std::fprintf(out, "%s: current commands: %llu obeyed", who_,
               static_cast<unsigned long long>(gate_.count(nodes::CommandVerdict::accepted)));
  for (std::size_t i = 1; i < nodes::kCommandVerdicts; ++i) {
    const auto v = static_cast<nodes::CommandVerdict>(i);
    std::fprintf(out, ", %llu %s", static_cast<unsigned long long>(gate_.count(v)), nodes::to_string(v));
  }
  std::fprintf(out, "; %llu writer lock(s)%s\n", static_cast<unsigned long long>(gate_.locks()),
               gate_.tripped() ? "; TRIPPED by a foreign writer" : "");
}

}  // namespace hdrive::service
