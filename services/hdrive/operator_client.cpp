#include "operator_client.h"

#include <unistd.h>

#include <map>
#include <thread>

#include "hdrive/nodes/supervisor_node.h"

namespace hdrive::tool {


using namespace std::chrono;

std::optional<signals::CommandKind> command_kind(const std::string& name) {
  return signals::enum_from_name<signals::CommandKind>(name);
}

OperatorClient::OperatorClient(transport::Participant& participant)
    : commands_(participant),
      acks_(participant),
      client_id_(static_cast<std::uint32_t>(getpid())),
      next_id_(static_cast<std::uint64_t>(steady_clock::now().time_since_epoch().count())) {}

bool OperatorClient::wait_for_supervisor(milliseconds timeout) {
  return wait_matched_stable(commands_, acks_, steady_clock::now() + timeout);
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
