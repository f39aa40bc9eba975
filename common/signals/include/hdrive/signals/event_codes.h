// Every event code (hdrive/event `code`) and status fault code (ServiceStatus `fault_code`) of
// every service, in one table: one number, one name, one meaning. Ranges by origin: 100 the
// transport's supervision (any service), 200 the plant sources (sim and bridge), 300 their
// command intake (300 + nodes::CommandVerdict), 400 the bridge's trips (400 + bridge::BridgeFault),
// 500 servo, 600 supervisor, 700 logger. 0 in fault_code: no fault.
#pragma once

#include <cstdint>
#include <string_view>

namespace hdrive::signals {

// X(name, code, meaning)
#define HDRIVE_EVENT_CODES(X)                                                                                    \
  X(incompatible_qos, 100, "a remote endpoint's QoS is incompatible with this one's (topic in the message)")      \
  X(no_writer_matched, 101, "a reader matched no writer for 3 s, or matched one again (info)")                    \
  X(command_watchdog, 201, "sim: no current command within the watchdog, currents zeroed (or resumed)")           \
  X(command_invalid, 202, "sim: a command non-finite or over the current limit refused, currents zeroed")         \
  X(plant_model_failed, 203, "sim: the plant model's state became non-finite, currents zeroed")                   \
  X(logger_stalled, 204, "sim: lockstep stopped waiting for a logger that made no progress")                      \
  X(source_active, 210, "plant source: selected by the supervisor, it obeys commands")                            \
  X(source_inactive, 211, "plant source: deselected, it ignores commands")                                        \
  X(command_refused_foreign_writer, 301, "plant source: a command from a writer other than its servo refused")    \
  X(command_refused_future, 302, "plant source: a command answering a sample not yet published refused")         \
  X(command_refused_stale, 303, "plant source: a command answering a too old sample refused")                     \
  X(command_refused_out_of_sequence, 304, "plant source: a command repeating or running backwards refused")       \
  X(command_refused_tripped, 305, "plant source: a command refused while the command gate is tripped")            \
  X(command_gate_tripped, 306, "plant source: a persistent foreign writer tripped the gate, amplifiers off")      \
  X(command_writer_locked, 307, "plant source: commands obeyed from a new servo writer")                          \
  X(command_gate_reset, 308, "plant source: the tripped command gate reset, the servo's next valid command obeyed") \
  X(bridge_command_timeout, 401, "bridge trip: no current command within the timeout, amplifiers off")            \
  X(bridge_late_command, 402, "bridge trip: commands late, amplifiers off")                                       \
  X(bridge_non_finite_command, 403, "bridge trip: a non-finite command, amplifiers off")                          \
  X(bridge_over_limit_command, 404, "bridge trip: a command over the current limit, amplifiers off")              \
  X(bridge_limit_switch, 405, "bridge trip: a limit switch, amplifiers off")                                      \
  X(bridge_amp_fault, 406, "bridge trip: an amplifier fault input, amplifiers off")                               \
  X(bridge_position_limit, 407, "bridge trip: a position beyond the travel, amplifiers off")                      \
  X(bridge_skew_limit, 408, "bridge trip: Y1 and Y2 apart beyond the skew limit, amplifiers off")                 \
  X(bridge_device_error, 409, "bridge trip: a card access failed, amplifiers off")                                \
  X(bridge_foreign_writer, 410, "bridge trip: a persistent foreign writer of current commands, amplifiers off")   \
  X(interlock_reset, 420, "bridge: interlocks reset, commands obeyed again")                                      \
  X(interlock_reset_refused, 421, "bridge: an interlock reset refused (an input still active)")                   \
  X(measured_missing, 501, "servo: no measured state within the sample timeout, currents zero")                   \
  X(measured_invalid, 502, "servo: a measured sample non-finite or out of order, currents zero")                  \
  X(setpoint_beyond_travel, 503, "servo: a set-point outside the travel limit refused, holding")                  \
  X(servo_measured_impostor, 504, "servo: a measured sample from a second writer of its plant source refused")    \
  X(setpoint_foreign_writer, 505, "servo: a set-point from a writer other than its supervisor refused")           \
  X(supervisor_fault, 601, "supervisor: a fault latched (cause in the message); send reset")                      \
  X(command_accepted, 620, "supervisor: an operator command carried out")                                         \
  X(command_refused, 621, "supervisor: an operator command refused (reason in the message)")                      \
  X(plant_feeds, 622, "supervisor: the selected plant source's first sample arrived")                             \
  X(supervisor_measured_impostor, 623, "supervisor: a measured sample from a second writer of its plant source refused") \
  X(log_storage_failed, 701, "logger: the log file could not be written (disk full, I/O error): rows lost")

enum class EventCode : std::uint32_t {
  none = 0,
#define HDRIVE_EVENT_CODE_ENUM(name, code, meaning) name = code,
  HDRIVE_EVENT_CODES(HDRIVE_EVENT_CODE_ENUM)
#undef HDRIVE_EVENT_CODE_ENUM
};

/// The code as carried in Event::code and ServiceStatus::fault_code.
[[nodiscard]] constexpr std::uint32_t code(EventCode c) { return static_cast<std::uint32_t>(c); }

struct EventCodeInfo {
  std::uint32_t code;
  std::string_view name;
  std::string_view meaning;
};

inline constexpr EventCodeInfo kEventCodes[] = {
#define HDRIVE_EVENT_CODE_INFO(name, code, meaning) {code, #name, meaning},
    HDRIVE_EVENT_CODES(HDRIVE_EVENT_CODE_INFO)
#undef HDRIVE_EVENT_CODE_INFO
};

/// The table's entry for `code`, nullptr for a code no service sends (0 included).
[[nodiscard]] constexpr const EventCodeInfo* event_code_info(std::uint32_t code) {
  for (const auto& e : kEventCodes) {
    if (e.code == code) return &e;
  }
  return nullptr;
}

/// The code's name ("measured_missing"), "none" for 0, "unknown" for a code not in the table.
[[nodiscard]] constexpr std::string_view event_code_name(std::uint32_t code) {
  if (code == 0) return "none";
  const EventCodeInfo* e = event_code_info(code);
  return e != nullptr ? e->name : std::string_view("unknown");
}

}  // namespace hdrive::signals
