// The operator's side of the graph: send a command and wait for its acknowledgement, read
// service status. Used by `hdrive cmd`, `hdrive status` and `hdrive demo`.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "hdrive/service/endpoints.h"

namespace hdrive::tool {

/// Transport settings of an operator tool: defaults, --transport-config, environment, flags
/// (the rest of argv in `rest`). Operator tools never need shared memory: they default to UDP.
[[nodiscard]] transport::TransportConfig tool_transport(int argc, const char* const* argv, std::vector<std::string>& rest);

/// "enable", "start", "select-plant", ... -> kind; nullopt for an unknown name.
[[nodiscard]] std::optional<signals::CommandKind> command_kind(const std::string& name);

class OperatorClient {
 public:
  explicit OperatorClient(transport::Participant& participant);

  /// Waits until a supervisor reads commands; false after `timeout`.
  bool wait_for_supervisor(std::chrono::milliseconds timeout);
  /// Sends a command and waits for its ack; nullopt when none came within `timeout`.
  std::optional<signals::CommandAck> send(signals::CommandKind kind, const std::string& argument,
                                          std::chrono::milliseconds timeout);

 private:
  service::Publisher<signals::OperatorCommand> commands_;
  service::Subscriber<signals::CommandAck> acks_;
  std::uint32_t client_id_;
  std::uint64_t next_id_;
};

/// Every service status seen within `listen` (transient-local: the last one of each service
/// arrives at once), newest per service.
[[nodiscard]] std::vector<signals::ServiceStatus> collect_status(transport::Participant& participant,
                                                                 std::chrono::milliseconds listen);

}  // namespace hdrive::tool
