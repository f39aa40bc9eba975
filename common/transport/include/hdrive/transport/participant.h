#pragma once
// Participant: one participant of the backend named by TransportConfig::vendor (Cyclone DDS by
// default, Fast DDS, or the in-memory backend for unit tests), with its endpoints in the
// configured domain and partition (docs/transport.md, "Backends"; src/backend.h). Construction
// decides whether shared memory is used (ShmMode, RouDi detection) and throws TransportError
// when it cannot start. Shared memory means the iceoryx fast path: fast-path topics between
// processes on this host go through raw iceoryx (src/iox_fast_path.h), whatever the DDS vendor;
// DDS carries everything else and the fast-path samples that readers off this host's iceoryx
// need. The in-memory backend never uses shared memory: it delivers between the participants of
// this process on the same domain and partition only.
// Not thread-safe: create readers and writers from one thread at start-up.

#include <memory>
#include <stdexcept>
#include <string>

#include "hdrive/transport/topics.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::transport {

/// A transport that cannot start (RouDi absent with shm: on, DDS entity creation failed, ...).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
class ParticipantBackend;
}

class Participant {
 public:
  explicit Participant(const TransportConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const TransportConfig& config() const noexcept { return config_; }
  /// True when SHM was configured (on, or auto with RouDi running): fast-path topics use iceoryx.
  bool shm_enabled() const noexcept { return shm_enabled_; }
  /// The iceoryx domain this participant's fast path is on ("" without SHM); announced in the
  /// USER_DATA of the participant and its fast-path endpoints.
  const std::string& iox_token() const noexcept { return iox_token_; }
  /// The backend of this participant (a DDS implementation, or memory).
  Vendor vendor() const noexcept { return config_.vendor; }

  /// The middleware side (src/backend.h), used by Writer/Reader to create their endpoints.
  detail::ParticipantBackend& backend() noexcept { return *backend_; }

 private:
  TransportConfig config_;
  bool shm_enabled_ = false;
  std::string iox_token_;
  std::unique_ptr<detail::ParticipantBackend> backend_;
};

}  // namespace hdrive::transport
