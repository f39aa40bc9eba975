// Participant: the shared-memory decision (RouDi detection, iceoryx runtime and token), then
// the backend named by the configuration (participant.h, backend.h).

#include "hdrive/transport/participant.h"

#include <atomic>
#include <cstdio>

#include "backend.h"
#include "hdrive/transport/domain_ports.h"
#include "hdrive/transport/roudi.h"
#include "hdrive/transport/security.h"
#include "iox_path.h"

namespace hdrive::transport {

namespace {

bool decide_shm(const TransportConfig& c) {
  if (c.shm == ShmMode::off) return false;
  if (roudi_reachable(c.roudi_socket)) {
    if (!roudi_stuck(c.roudi_socket)) return true;
    if (c.shm == ShmMode::on) throw TransportError(roudi_stuck_message(c.roudi_socket, c.roudi_config));
    std::fprintf(stderr, "hdrive transport: %s; shm: auto, so running without shared memory (UDP only)\n",
                 roudi_stuck_message(c.roudi_socket, c.roudi_config).c_str());
    return false;
  }
  if (c.shm == ShmMode::on) throw TransportError(roudi_missing_message(c.roudi_socket, c.roudi_config));
  std::fprintf(stderr, "hdrive transport: RouDi is not running (%s); shm: auto, so running without shared memory (UDP only)\n",
               c.roudi_socket.c_str());
  return false;
}

// Once per process: a tool opening several participants says it once.
void warn_if_ephemeral(int domain) {
  static std::atomic<bool> said{false};
  const auto ephemeral = ephemeral_port_range();
  if (!ephemeral) return;
  const std::string w = ephemeral_overlap_warning(domain, *ephemeral);
  if (!w.empty() && !said.exchange(true)) std::fprintf(stderr, "hdrive transport: warning: %s\n", w.c_str());
}

}  // namespace

Participant::Participant(const TransportConfig& config) : config_(config) {
  validate(config_, "transport configuration");
  if (config_.vendor == Vendor::memory) {  // one process, no middleware: nothing to share memory with
    backend_ = detail::make_memory_participant(config_);
    return;
  }
  warn_if_ephemeral(config_.domain);
  if (config_.security.enabled()) {
    // Raw iceoryx carries no DDS Security: a secured participant runs UDP only (validate()
    // refuses shm: on with security), so every sample passes authentication and access control.
    check_security_files(security_files(config_.security));
    shm_enabled_ = false;
  } else {
    shm_enabled_ = decide_shm(config_);
  }
  if (shm_enabled_) {
    detail::iox_path::ensure_runtime(config_.shm_log_level);
    iox_token_ = detail::iox_path::local_token(config_.roudi_socket);
    for (std::size_t i = 0; i < kTopics.size(); ++i) {
      if (kTopics[i].profile == QosProfile::fast_path) (void)detail::iox_path::service_of(config_, i);  // partition length
    }
  }
  backend_ = config_.vendor == Vendor::fastdds ? detail::make_fast_participant(config_, iox_token_)
                                               : detail::make_cyclone_participant(config_, iox_token_);
}

Participant::~Participant() = default;

}  // namespace hdrive::transport
