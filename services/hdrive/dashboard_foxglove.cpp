#include "dashboard_foxglove.h"

#include <cmath>

namespace hdrive::tool {

using nlohmann::json;

namespace {

constexpr std::uint32_t kTelemetry = 1, kStatus = 2, kEvent = 3;
constexpr const char* kServices[] = {"supervisor", "servo", "telemetry"};
/// Each service's status at most this often: with up to 12 services the channel stays <= kMaxRate.
constexpr std::uint64_t kStatusSpacingNs = 200'000'000;

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

/// "servo.crossover_hz" -> ("servo", "crossover_hz"); false without a known service prefix.
bool split_name(const std::string& full, std::string& service, std::string& name) {
  const auto dot = full.find('.');
  if (dot == std::string::npos) return false;
  service = full.substr(0, dot);
  name = full.substr(dot + 1);
  for (const char* s : kServices) {
    if (service == s) return !name.empty();
  }
  return false;
}

json parameter_json(const std::string& service, const signals::ParameterAnswer& a) {
  return {{"name", service + "." + std::string(a.name.view())}, {"value", a.value}, {"type", "float64"}};
}

}  // namespace

FoxgloveBridge::FoxgloveBridge(DashboardServer& server, unsigned domain, bool read_only, ParamThread params)
    : server_(server), domain_(domain), read_only_(read_only), params_(std::move(params)) {
  channels_.push_back({kTelemetry, "hdrive/telemetry", "hdrive.Telemetry", schema_json<signals::Telemetry>("hdrive.Telemetry")});
  channels_.push_back({kStatus, "hdrive/status", "hdrive.ServiceStatus", schema_json<signals::ServiceStatus>("hdrive.ServiceStatus")});
  channels_.push_back({kEvent, "hdrive/event", "hdrive.Event", schema_json<signals::Event>("hdrive.Event")});
}

std::vector<Message> FoxgloveBridge::on_connect(std::uint64_t client) {
  subscriptions_[client];
  json info{{"op", "serverInfo"},
            {"name", "hdrive dashboard"},
            {"capabilities", json::array({"parameters"})},
            {"metadata", {{"domain", std::to_string(domain_)}, {"max_rate_hz", std::to_string(kMaxRate)}}},
            {"sessionId", std::to_string(reinterpret_cast<std::uintptr_t>(this)) + "-" + std::to_string(domain_)}};
  json channels = json::array();
  for (const auto& c : channels_) {
    channels.push_back({{"id", c.id}, {"topic", c.topic}, {"encoding", "json"}, {"schemaName", c.schema_name},
                        {"schemaEncoding", "jsonschema"}, {"schema", c.schema.dump()}});
  }
  return {text_frame(info.dump()), text_frame(json{{"op", "advertise"}, {"channels", channels}}.dump())};
}

void FoxgloveBridge::status_message(std::uint64_t client, int level, const std::string& message) {
  server_.send_to(client, text_frame(json{{"op", "status"}, {"level", level}, {"message", message}}.dump()));
}

void FoxgloveBridge::on_message(std::uint64_t client, const std::string& text) {
  const json m = json::parse(text, nullptr, false);
  if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) return status_message(client, 2, "not a JSON object with an op");
  const std::string op = m["op"];
  try {
    auto& subs = subscriptions_[client];
    if (op == "subscribe") {
      for (const auto& s : m.at("subscriptions")) {
        const std::uint32_t id = s.at("id"), channel = s.at("channelId");
        if (subs.count(id) > 0) {
          status_message(client, 2, "subscription id " + std::to_string(id) + " is in use");
        } else if (channel < kTelemetry || channel > kEvent) {
          status_message(client, 1, "no channel " + std::to_string(channel));
        } else {
          subs[id] = channel;
        }
      }
    } else if (op == "unsubscribe") {
      for (const auto& id : m.at("subscriptionIds")) subs.erase(id.get<std::uint32_t>());
    } else if (op == "getParameters") {
      get_parameters(client, m);
    } else if (op == "setParameters") {
      set_parameters(client, m);
    } else {
      status_message(client, 1, "op '" + op + "' is not served (capabilities: parameters)");
    }
  } catch (const json::exception& e) {
    status_message(client, 2, op + ": " + e.what());
  }
}

void FoxgloveBridge::publish(Channel& c, const json& payload, std::uint64_t receive_ns) {
  c.last_ns = std::max(receive_ns, c.last_ns + 1);
  std::string body;  // one payload for every subscriber; the 13-byte header differs per subscription
  for (auto& [client, subs] : subscriptions_) {
    for (const auto& [sub, channel] : subs) {
      if (channel != c.id) continue;
      if (body.empty()) body = payload.dump();
      std::string frame;
      frame.reserve(13 + body.size());
      frame.push_back(1);  // messageData
      put_le(frame, sub, 4);
      put_le(frame, c.last_ns, 8);
      frame += body;
      server_.send_to(client, binary_frame(std::move(frame)));
    }
  }
}

void FoxgloveBridge::telemetry(const std::vector<signals::Telemetry>& batch, std::uint64_t receive_ns) {
  for (const auto& s : batch) {
    // Decimated by the samples' own clock; a clock that starts again (a new run) starts again here.
    if (telemetry_seen_ && s.t >= last_telemetry_t_ && s.t < last_telemetry_t_ + 1.0 / kMaxRate) continue;
    telemetry_seen_ = true;
    last_telemetry_t_ = s.t;
    publish(channels_[0], object_json(s), receive_ns);
  }
}

void FoxgloveBridge::status(const signals::ServiceStatus& s, std::uint64_t receive_ns) {
  auto& last = status_sent_[s.service_id];
  if (last != 0 && receive_ns < last + kStatusSpacingNs) return;
  last = receive_ns;
  publish(channels_[1], object_json(s), receive_ns);
}

void FoxgloveBridge::event(const signals::Event& e, std::uint64_t receive_ns) {
  // Events come as things happen; a burst beyond kMaxRate in one second is not offered.
  if (receive_ns >= event_window_ns_ + 1'000'000'000) {
    event_window_ns_ = receive_ns;
    events_in_window_ = 0;
  }
  if (++events_in_window_ > kMaxRate) return;
  publish(channels_[2], object_json(e), receive_ns);
}

void FoxgloveBridge::queue(std::uint64_t client, const std::string& op, std::function<void(ParamClient&)> work) {
  if (!params_(std::move(work))) status_message(client, 2, op + ": too many parameter requests pending; ask again");
}

void FoxgloveBridge::get_parameters(std::uint64_t client, const json& m) {
  const json id = m.contains("id") ? m["id"] : json();
  std::map<std::string, std::vector<std::string>> wanted;  // service -> names (empty: all)
  for (const auto& n : m.value("parameterNames", json::array())) {
    std::string service, name;
    if (!split_name(n.get<std::string>(), service, name)) {
      status_message(client, 2, "no parameter '" + n.get<std::string>() + "' (names are supervisor.K, servo.K, telemetry.K)");
      continue;
    }
    wanted[service].push_back(name);
  }
  if (m.value("parameterNames", json::array()).empty()) {
    for (const char* s : kServices) wanted[s];
  }
  if (wanted.empty()) return;
  queue(client, "getParameters", [this, client, id, wanted](ParamClient& pc) {
    json values = json::array(), errors = json::array();
    for (const auto& [service, names] : wanted) {
      ParamCall call{names.empty() ? signals::ParameterOp::list : signals::ParameterOp::get, service, names, {}, 0, true};
      const ParamOutcome r = pc.call(call, std::chrono::milliseconds(5000));
      for (const auto& a : r.answers) values.push_back(parameter_json(service, a));
      if (r.status != ParamOutcome::Status::answered) errors.push_back(service + ": " + r.error);
    }
    server_.post([this, client, id, values, errors] {
      for (const auto& e : errors) status_message(client, 2, e.get<std::string>());
      json reply{{"op", "parameterValues"}, {"parameters", values}};
      if (!id.is_null()) reply["id"] = id;
      server_.send_to(client, text_frame(reply.dump()));
    });
  });
}

void FoxgloveBridge::set_parameters(std::uint64_t client, const json& m) {
  const json id = m.contains("id") ? m["id"] : json();
  if (read_only_) return status_message(client, 2, "setParameters: the dashboard runs --read-only");
  std::map<std::string, ParamCall> calls;  // one request per service: validated together, applied together
  for (const auto& p : m.at("parameters")) {
    const std::string full = p.at("name");
    std::string service, name;
    if (!split_name(full, service, name)) {
      status_message(client, 2, "no parameter '" + full + "' (names are supervisor.K, servo.K, telemetry.K)");
      continue;
    }
    if (!p.contains("value") || !p["value"].is_number()) {
      status_message(client, 2, "refused (wrong_type): " + full + ": hdrive's parameters are numbers");
      continue;
    }
    ParamCall& c = calls[service];
    c.op = signals::ParameterOp::set;
    c.service = service;
    c.names.push_back(name);
    c.values.push_back(p["value"].get<double>());
  }
  if (calls.empty()) return;
  queue(client, "setParameters", [this, client, id, calls](ParamClient& pc) {
    json values = json::array(), errors = json::array();
    for (const auto& [service, call] : calls) {
      ParamOutcome r = pc.call(call, std::chrono::milliseconds(5000));
      if (r.status != ParamOutcome::Status::answered) {
        errors.push_back(service + ": " + r.error);
        // The answer is the values in force, which a refused set left as they were.
        r = pc.call(ParamCall{signals::ParameterOp::get, service, call.names, {}, 0, true}, std::chrono::milliseconds(5000));
      }
      for (const auto& a : r.answers) values.push_back(parameter_json(service, a));
    }
    server_.post([this, client, id, values, errors] {
      for (const auto& e : errors) status_message(client, 2, e.get<std::string>());
      json reply{{"op", "parameterValues"}, {"parameters", values}};
      if (!id.is_null()) reply["id"] = id;
      server_.send_to(client, text_frame(reply.dump()));
    });
  });
}

}  // namespace hdrive::tool
