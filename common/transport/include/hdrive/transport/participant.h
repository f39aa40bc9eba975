#pragma once
// Participant: one DDS domain participant with its publisher and subscriber (both in the
// configured partition) and the topics created on demand. Construction decides whether shared
// memory is used (ShmMode, RouDi detection) and throws TransportError when it cannot start.
// Shared memory means the iceoryx fast path: fast-path topics between processes on this host go
// through raw iceoryx (src/iox_path.h), whatever the DDS vendor; DDS carries everything else and
// the fast-path samples that readers off this host's iceoryx need (docs/transport.md).
// Not thread-safe: create readers and writers from one thread at start-up.
// The DDS implementation is TransportConfig::vendor (Cyclone DDS by default, or Fast DDS); every
// class of this API behaves the same on both (docs/transport.md, "Backends").

#include <array>
#include <cstddef>
#include <cstdint>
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

/// Middleware entity handle (a dds_entity_t for the Cyclone backend).
using EntityHandle = std::int32_t;

namespace detail::fast {
struct State;
}
namespace detail {
class MatchMonitor;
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
  /// The DDS implementation of this participant.
  Vendor vendor() const noexcept { return config_.vendor; }

  // Backend internals used by Writer/Reader (the EntityHandles are Cyclone's; 0 on Fast DDS).
  EntityHandle participant() const noexcept { return participant_; }
  EntityHandle publisher() const noexcept { return publisher_; }
  EntityHandle subscriber() const noexcept { return subscriber_; }
  /// The topic entity of kTopics[index], created on first use.
  EntityHandle topic(std::size_t index);
  /// Fast DDS entities; nullptr on Cyclone.
  detail::fast::State* fast_state() const noexcept { return fast_.get(); }
  /// Cyclone with the iceoryx fast path: who recounts the writers' network readers; else nullptr.
  detail::MatchMonitor* match_monitor() const noexcept { return monitor_.get(); }

 private:
  TransportConfig config_;
  bool shm_enabled_ = false;
  std::string iox_token_;
  EntityHandle participant_ = 0;
  EntityHandle publisher_ = 0;
  EntityHandle subscriber_ = 0;
  std::array<EntityHandle, kTopics.size()> topics_{};
  std::unique_ptr<detail::fast::State> fast_;
  std::unique_ptr<detail::MatchMonitor> monitor_;  // destroyed first: its thread uses the writers' entities
};

}  // namespace hdrive::transport
