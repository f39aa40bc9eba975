#pragma once
// Named QoS profiles of the hdrive transport (docs/transport.md, "QoS profiles").
// Every topic uses exactly one profile, declared in topics.h; services never build QoS ad hoc.

#include <cstdint>
#include <string_view>

namespace hdrive::transport {

/// The four QoS profiles. Their exact policies are listed in docs/transport.md.
enum class QosProfile : std::uint8_t {
  /// Per-cycle loop data. Reliable, KEEP_LAST(depth), VOLATILE, AUTOMATIC liveliness with an
  /// infinite lease, infinite deadline, ignorelocal NONE: eligible for iceoryx shared memory and
  /// zero-copy loans. Reliable + keep-last never blocks the writer (old samples are overwritten)
  /// and repairs UDP losses while the sample is still in the history. Because SHM forbids
  /// deadline/liveliness QoS, fast-path watchdogs are done by the application (seq, t).
  fast_path,
  /// Heartbeats and state (hdrive/status). Reliable, TRANSIENT_LOCAL, KEEP_LAST(1) per instance,
  /// AUTOMATIC liveliness with a finite lease and a deadline: a killed peer shows up as
  /// liveliness lost, a silent one as a missed deadline. Never over SHM (finite deadline).
  supervision,
  /// Operator commands and acknowledgements. Reliable, KEEP_ALL, VOLATILE: no command is lost
  /// to history overwrite; the writer blocks at most command_max_blocking when readers lag.
  command,
  /// Telemetry for remote tools. Best-effort, KEEP_LAST(depth), VOLATILE: a slow tool never
  /// slows the loop.
  telemetry,
};

/// Tunable numbers of the profiles (YAML transport.qos.*); durations in seconds [s].
struct QosSettings {
  /// KEEP_LAST depth of fast-path writers and readers. Over SHM every sample kept in a writer's
  /// or reader's history holds an iceoryx chunk, so depth multiplies the shared pool's use; the
  /// logger alone reads with deep histories (services/logger).
  std::int32_t fast_path_depth = 8;
  std::int32_t telemetry_depth = 8;       ///< KEEP_LAST depth of telemetry
  double supervision_deadline = 0.5;      ///< [s] max gap between samples of one instance
  double supervision_lease = 1.0;         ///< [s] AUTOMATIC liveliness lease of supervision writers
  double command_max_blocking = 0.1;      ///< [s] max time a reliable command write may block
};

/// Lower-case profile name as used in docs and YAML ("fast_path", ...).
constexpr std::string_view profile_name(QosProfile p) noexcept {
  switch (p) {
    case QosProfile::fast_path: return "fast_path";
    case QosProfile::supervision: return "supervision";
    case QosProfile::command: return "command";
    case QosProfile::telemetry: return "telemetry";
  }
  return "?";
}

}  // namespace hdrive::transport
