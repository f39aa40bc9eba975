// The Foxglove WebSocket protocol on the dashboard's server (subprotocols foxglove.sdk.v1 and
// foxglove.websocket.v1; docs/dashboard.md "Foxglove and Lichtblick"): serverInfo, the channels
// hdrive/telemetry, hdrive/status and hdrive/event advertised as JSON with a JSON Schema each,
// subscribe / unsubscribe, binary messageData, and getParameters / setParameters mapped onto the
// services' live parameters (SERVICE.NAME) through ParamClient, so a set from Foxglove obeys the
// same rules as hdrive param. Telemetry is offered at most at kMaxRate (decimated by its t).
// Everything here runs on the server's I/O thread; parameter requests go to the param thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "dashboard_server.h"
#include "hdrive/signals/messages.h"
#include "hdrive/signals/reflect.h"
#include "param_client.h"

namespace hdrive::tool {

template <typename Field>
nlohmann::json field_json(const Field& f) {
  if constexpr (signals::is_text_v<Field>) {
    return std::string(f.view());
  } else if constexpr (std::is_enum_v<Field>) {
    return static_cast<int>(f);
  } else {
    return f;
  }
}

/// A message as a JSON object of its fields.
template <typename T>
nlohmann::json object_json(const T& msg) {
  nlohmann::json o = nlohmann::json::object();
  signals::Reflect<T>::visit(msg, [&](const char* name, const char*, const char*, const auto& f) { o[name] = field_json(f); });
  return o;
}

/// The JSON Schema of object_json<T>'s output (types, units and meanings from the field lists).
template <typename T>
nlohmann::json schema_json(const std::string& title) {
  nlohmann::json props = nlohmann::json::object(), required = nlohmann::json::array();
  const T none{};
  signals::Reflect<T>::visit(none, [&](const char* name, const char* unit, const char* what, const auto& f) {
    using F = std::decay_t<decltype(f)>;
    const char* type = signals::is_text_v<F> ? "string"
                       : std::is_same_v<F, bool> ? "boolean"
                       : std::is_floating_point_v<F> ? "number"
                                                     : "integer";  // integers and enums
    std::string description = what;
    if (*unit != '\0') description += std::string(" [") + unit + "]";
    props[name] = {{"type", type}, {"description", description}};
    required.push_back(name);
  });
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"}, {"title", title}, {"type", "object"},
          {"properties", props}, {"required", required}};
}

class FoxgloveBridge {
 public:
  /// At most this many messages per second on a channel (Foxglove and Lichtblick warn above it).
  static constexpr double kMaxRate = 60.0;
  /// Queues work for the param thread (with the Foxglove connections' ParamClient); false when
  /// too much is pending already.
  using ParamThread = std::function<bool(std::function<void(ParamClient&)>)>;

  FoxgloveBridge(DashboardServer& server, unsigned domain, bool read_only, ParamThread params);

  std::vector<Message> on_connect(std::uint64_t client);
  void on_message(std::uint64_t client, const std::string& text);
  void on_close(std::uint64_t client) { subscriptions_.erase(client); }
  /// New samples, with the time they were taken from DDS [ns since the epoch].
  void telemetry(const std::vector<signals::Telemetry>& batch, std::uint64_t receive_ns);
  void status(const signals::ServiceStatus& s, std::uint64_t receive_ns);
  void event(const signals::Event& e, std::uint64_t receive_ns);

  struct Channel {
    std::uint32_t id;
    std::string topic, schema_name;
    nlohmann::json schema;
    std::uint64_t last_ns = 0;  ///< last messageData timestamp (kept strictly increasing)
  };

 private:
  void publish(Channel& c, const nlohmann::json& payload, std::uint64_t receive_ns);
  void status_message(std::uint64_t client, int level, const std::string& message);
  void get_parameters(std::uint64_t client, const nlohmann::json& m);
  void set_parameters(std::uint64_t client, const nlohmann::json& m);
  void queue(std::uint64_t client, const std::string& op, std::function<void(ParamClient&)> work);

  DashboardServer& server_;
  unsigned domain_;
  bool read_only_;
  ParamThread params_;
  std::vector<Channel> channels_;
  double last_telemetry_t_ = 0.0;
  bool telemetry_seen_ = false;
  std::map<std::uint32_t, std::uint64_t> status_sent_;  ///< service id -> last sent [ns]
  std::uint64_t event_window_ns_ = 0;
  int events_in_window_ = 0;
  /// client -> subscription id -> channel id
  std::map<std::uint64_t, std::map<std::uint32_t, std::uint32_t>> subscriptions_;
};

}  // namespace hdrive::tool
