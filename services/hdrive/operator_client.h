// The operator's side of the graph: send a command and wait for its acknowledgement, read
// service status. Used by `hdrive cmd`, `hdrive status` and `hdrive demo`.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/service/endpoints.h"

namespace hdrive::tool {

/// "enable", "start", "select-plant", ... -> kind; nullopt for an unknown name.
[[nodiscard]] std::optional<signals::CommandKind> command_kind(const std::string& name);

/// Waits until `writer` matched a reader and `reader` a writer, then until the writer's reader
/// count has been stable for 300 ms: a command topic has several readers and volatile
/// durability, so a sample published at the first match is lost for every reader not matched yet,
/// and a match seen here may not be complete on the reader's side (discovery is asymmetric).
/// False when `deadline` passed before the first matches.
template <class W, class R>
bool wait_matched_stable(W& writer, R& reader, std::chrono::steady_clock::time_point deadline) {
  using namespace std::chrono;
  while (writer.writer().status().matched_readers < 1 || reader.reader().status().matched_writers < 1) {
    if (steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(10));
  }
  auto readers = writer.writer().status().matched_readers;
  auto stable_since = steady_clock::now();
  while (steady_clock::now() - stable_since < milliseconds(300) && steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
    if (const auto now = writer.writer().status().matched_readers; now != readers) {
      readers = now;
      stable_since = steady_clock::now();
    }
  }
  return true;
}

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
