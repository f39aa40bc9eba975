#include "operator_client.h"

#include <unistd.h>

#include <cstdlib>
#include <map>
#include <string_view>
#include <thread>

#include "hdrive/nodes/supervisor_node.h"

namespace hdrive::tool {

transport::TransportConfig tool_transport(int argc, const char* const* argv, std::vector<std::string>& rest) {
  transport::TransportConfig c = transport::transport_config_from_args(argc, argv, &rest);
  bool shm_given = std::getenv("HDRIVE_SHM") != nullptr;
  for (int i = 0; i < argc; ++i) shm_given = shm_given || std::string_view(argv[i]).rfind("--shm", 0) == 0;
  if (!shm_given) c.shm = transport::ShmMode::off;
  return c;
}

using namespace std::chrono;

std::optional<signals::CommandKind> command_kind(const std::string& name) {
  using K = signals::CommandKind;
  for (K k : {K::enable, K::disable, K::hold, K::start, K::stop, K::estop, K::reset, K::select_plant}) {
    if (name == nodes::command_name(k)) return k;
  }
  return std::nullopt;
}

OperatorClient::OperatorClient(transport::Participant& participant)
    : commands_(participant),
      acks_(participant),
      client_id_(static_cast<std::uint32_t>(getpid())),
      next_id_(static_cast<std::uint64_t>(steady_clock::now().time_since_epoch().count())) {}

bool OperatorClient::wait_for_supervisor(milliseconds timeout) {
  const auto deadline = steady_clock::now() + timeout;
  while (commands_.writer().status().matched_readers < 1 || acks_.reader().status().matched_writers < 1) {
    if (steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(10));
  }
  // hdrive/operator_command has several readers (supervisor, logger, bridge) and volatile
  // durability: publishing at the first match loses the command for every reader not matched
  // yet, and a match seen here may not be complete on the reader's side (discovery is
  // asymmetric). Wait until the reader count has been stable for a moment.
  auto readers = commands_.writer().status().matched_readers;
  auto stable_since = steady_clock::now();
  while (steady_clock::now() - stable_since < milliseconds(300) && steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
    const auto now_readers = commands_.writer().status().matched_readers;
    if (now_readers != readers) {
      readers = now_readers;
      stable_since = steady_clock::now();
    }
  }
  return true;
}

std::optional<signals::CommandAck> OperatorClient::send(signals::CommandKind kind, const std::string& argument,
                                                        milliseconds timeout) {
  signals::OperatorCommand c;
  c.command_id = ++next_id_;
  c.client_id = client_id_;
  c.kind = kind;
  c.argument.assign(argument);
  if (!commands_.publish(c)) return std::nullopt;
  const auto deadline = steady_clock::now() + timeout;
  std::optional<signals::CommandAck> ack;
  while (!ack && steady_clock::now() < deadline) {
    if (!acks_.wait(duration_cast<nanoseconds>(deadline - steady_clock::now()))) continue;
    acks_.take_each([&](const signals::CommandAck& a) {
      if (a.command_id == c.command_id && a.client_id == client_id_) ack = a;
    });
  }
  return ack;
}

std::vector<signals::ServiceStatus> collect_status(transport::Participant& participant, milliseconds listen) {
  service::Subscriber<signals::ServiceStatus> sub(participant);
  std::map<std::uint32_t, signals::ServiceStatus> latest;
  const auto deadline = steady_clock::now() + listen;
  while (steady_clock::now() < deadline) {
    if (sub.wait(duration_cast<nanoseconds>(deadline - steady_clock::now()))) {
      sub.take_each([&](const signals::ServiceStatus& s) { latest[s.service_id] = s; });
    }
  }
  std::vector<signals::ServiceStatus> out;
  for (const auto& [id, s] : latest) out.push_back(s);
  return out;
}

}  // namespace hdrive::tool
