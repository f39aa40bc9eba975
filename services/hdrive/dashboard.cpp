// hdrive dashboard: attaches to the graph on a DDS domain like hdrive echo and serves one page
// (services/hdrive/dashboard/) with live plots of hdrive/telemetry, the service table, the event
// list, the operator commands and the parameter panel; on the same port it speaks the Foxglove
// WebSocket protocol (foxglove_channels.h). Four threads of its own, none in the graph's loops:
//   main:     polls the DDS readers every 5 ms and posts what it took to the I/O thread;
//   I/O:      the HTTP + WebSocket server (dashboard_server.h): state, JSON, per-client queues;
//   command:  sends queued operator commands through OperatorClient (as hdrive cmd) and posts
//             each answer back, so a command waiting for its ack never stalls the plots;
//   param:    runs parameter requests through ParamClient (as hdrive param) and posts the answers.
// It only reads DDS, sends operator commands and parameter requests; the supervisor and the
// services check them as they check hdrive cmd and hdrive param.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <future>
#include <optional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <unistd.h>

#include "dashboard_foxglove.h"
#include "dashboard_server.h"
#include "hdrive/cli/arg_parser.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/runtime/data_dir.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/deployment.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/signals/reflect.h"
#include "hdrive/tuning/params.h"
#include "operator_client.h"
#include "param_client.h"
#include "tool_transport.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

using namespace std::chrono;
using nlohmann::json;

/// A telemetry sample as an array in field order (the page gets the names once, in hello).
json row_json(const signals::Telemetry& msg) {
  json a = json::array();
  signals::Reflect<signals::Telemetry>::visit(msg, [&](const char*, const char*, const char*, const auto& f) { a.push_back(field_json(f)); });
  return a;
}

Message text(const json& j) { return text_frame(j.dump()); }

struct CommandRequest {
  std::uint64_t client = 0;
  json request_id;
  signals::CommandKind kind{};
  std::string name, argument;
};

/// The command and param threads' work: one item at a time, in order, like a person at a terminal.
template <class Item>
class WorkQueue {
 public:
  static constexpr std::size_t kMaxPending = 64;
  /// False when kMaxPending items wait already (a client that floods requests is refused, not queued).
  [[nodiscard]] bool push(Item r) {
    {
      const std::lock_guard lock(mutex_);
      if (queue_.size() >= kMaxPending) return false;
      queue_.push_back(std::move(r));
    }
    cv_.notify_one();
    return true;
  }
  /// Waits up to `timeout` for a request; nullopt on timeout or once closed.
  std::optional<Item> pop(milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
    if (closed_ || queue_.empty()) return std::nullopt;
    Item r = std::move(queue_.front());
    queue_.pop_front();
    return r;
  }
  void close() {
    {
      const std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  [[nodiscard]] bool closed() {
    const std::lock_guard lock(mutex_);
    return closed_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool closed_ = false;
};

/// What the page is shown; lives on the I/O thread.
struct View {
  std::deque<signals::Telemetry> history;
  std::size_t history_max = 0;
  std::map<std::uint32_t, signals::ServiceStatus> services;
  std::deque<json> events, acks;
  std::uint64_t telemetry_samples = 0, events_seen = 0, telemetry_batches = 0;
};

constexpr std::size_t kEventsKept = 200;
constexpr std::size_t kAcksKept = 50;

}  // namespace

namespace {

/// The value of --config FILE / --config=FILE in `args`, or "".
std::string config_argument(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--config" && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--config=", 0) == 0) return args[i].substr(9);
  }
  return "";
}

}  // namespace

int dashboard(int argc, const char* const* argv) {
  // --config FILE (as hdrive launch starts it): services.dashboard gives the defaults of the
  // options below (read before they are declared), and the transport is the graph's
  // (transport_for: the file, services.dashboard.dds and host, then HDRIVE_* and the flags), as
  // every service of the file gets it.
  std::string config = config_argument(std::vector<std::string>(argv + 1, argv + argc));
  service::DashboardSettings ds;
  std::optional<service::DeploymentConfig> deployment;
  if (!config.empty()) {
    try {
      deployment = service::load_deployment(config);
      ds = deployment->dashboard;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hdrive dashboard: %s\n", e.what());
      return 2;
    }
  }
  std::string bind = ds.bind, token = ds.token, web = ds.web;
  int port = ds.port, queue = ds.client_queue, sndbuf = ds.client_sndbuf;
  double history = ds.history, ack_timeout = ds.ack_timeout;
  bool read_only = ds.read_only;
  cli::ArgParser p("hdrive dashboard",
                   "Serves a web page showing the graph on this domain live: plots of hdrive/telemetry, the\n"
                   "service table, the events, buttons for the operator commands (sent as hdrive cmd sends\n"
                   "them, checked by the supervisor) and the live parameters (set as hdrive param sets them).\n"
                   "Foxglove and Lichtblick connect to ws://HOST:PORT/ (Foxglove WebSocket protocol).\n"
                   "Binds 127.0.0.1 unless --bind says otherwise; any other address needs --token, which\n"
                   "every request then carries (?token=T once, then a cookie; Foxglove: ws://HOST:PORT/?token=T).");
  p.option("config", &config, "FILE",
           "deployment file: its services.dashboard section sets the defaults of the options below, its "
           "transport the graph's (hdrive launch starts the dashboard so; docs/deployment.md)");
  p.option("port", &port, "N", "TCP port (default 8080; 0: any free port, printed)", 0, 65535);
  p.option("bind", &bind, "ADDR", "address to listen on (default 127.0.0.1)");
  p.option("token", &token, "T", "secret every request must carry (required off localhost)");
  p.option("web", &web, "DIR", "the page's files (default: the data folder's dashboard/, <prefix>/share/hdrive/dashboard)");
  p.option("history", &history, "S", "telemetry a newly opened page gets at once (default 30 s)", 0.0, 600.0);
  p.option("client-queue", &queue, "N", "messages queued per browser before its new ones are dropped (default 256)", 4, 100000);
  p.option("client-sndbuf", &sndbuf, "BYTES",
           "kernel send buffer of each WebSocket (default 0: the system's, which grows to megabytes); small, a client "
           "that stops reading fills it, and then its queue, within seconds (tests)", 0, 64 << 20);
  p.option("ack-timeout", &ack_timeout, "S", "how long a command waits for the supervisor's ack (default 5 s)", 0.1, 600.0);
  p.flag("read-only", &read_only, "no operator commands and no parameter sets (page and Foxglove)");
  transport::TransportFlags flags;
  add_tool_transport(p, flags);
  p.epilog("docs/dashboard.md describes the page and its protocol.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  transport::TransportConfig tc;
  if (deployment) {
    try {
      tc = service::transport_for(*deployment, "dashboard");
      transport::apply_transport_environment(tc);
      flags.apply(tc);
      transport::validate(tc, config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hdrive dashboard: %s\n", e.what());
      return 2;
    }
  } else if (const auto t = tool_transport(p, flags)) {
    tc = *t;
  } else {
    return 2;
  }
  if (web.empty()) {
    try {
      web = runtime::data_path("dashboard");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hdrive dashboard: %s (or give --web DIR)\n", e.what());
      return 2;
    }
  }
  if (!service::is_loopback_address(bind) && token.empty()) {
    std::fprintf(stderr, "hdrive dashboard: --bind %s is reachable from other hosts: give --token T\n", bind.c_str());
    return 2;
  }
  runtime::install_stop_handlers();
  transport::Participant participant(tc);
  View view;
  // Kept by time; the count bounds it at services.telemetry.rate's maximum, 1 kHz.
  view.history_max = static_cast<std::size_t>(history * 1000.0);
  json fields = json::array();
  const signals::Telemetry none{};
  signals::Reflect<signals::Telemetry>::visit(none, [&](const char* name, const char* unit, const char* what, const auto&) {
    fields.push_back({{"name", name}, {"unit", unit}, {"description", what}});
  });
  WorkQueue<CommandRequest> commands;
  WorkQueue<std::function<void(ParamClient& page, ParamClient& foxglove)>> param_work;
  std::unique_ptr<DashboardServer> server;
  auto status_json = [&] {
    json services = json::array();
    for (const auto& [id, s] : view.services) {
      json j = object_json(s);
      j["fault_name"] = signals::event_code_name(s.fault_code);
      services.push_back(std::move(j));
    }
    return json{{"type", "status"}, {"services", services}, {"telemetry_samples", view.telemetry_samples}};
  };
  DashboardServer::Handlers handlers;
  std::function<void(std::uint64_t, const std::string&)> handle_message;
  std::unique_ptr<FoxgloveBridge> foxglove;
  handlers.on_connect = [&](std::uint64_t client, WsProtocol protocol) {
    if (protocol == WsProtocol::foxglove) return foxglove->on_connect(client);
    json rows = json::array();
    for (const auto& s : view.history) rows.push_back(row_json(s));
    json hello{{"type", "hello"},
               {"domain", tc.domain},
               {"client", client},
               {"commands", !read_only},
               {"parameters", !read_only},
               {"telemetry_fields", fields},
               {"telemetry_batch", view.telemetry_batches},
               {"history", rows},
               {"events", json(view.events)},
               {"acks", json(view.acks)},
               // The enumerations' names from signals/enums.h, so the page holds no copy of them.
               {"names", {{"lifecycle", signals::kLifecycleNames},
                          {"supervisor_state", signals::kSupervisorStateNames},
                          {"severity", signals::kSeverityNames}}}};
    return std::vector<Message>{text(hello), text(status_json())};
  };
  handlers.on_message = [&](std::uint64_t client, WsProtocol protocol, const std::string& body) {
    if (protocol == WsProtocol::foxglove) return foxglove->on_message(client, body);
    try {
      handle_message(client, body);
    } catch (const json::exception&) {  // a field of the wrong type: not a request
    }
  };
  handlers.on_close = [&](std::uint64_t client) { foxglove->on_close(client); };
  // The page's parameter panel: {"type": "param", "id", "op": list|get|set, "service", "names", "values"}.
  auto handle_param = [&](std::uint64_t client, const json& m) {
    const json id = m.contains("id") ? m["id"] : json();
    ParamCall call;
    call.service = m.value("service", "");
    const std::string op = m.value("op", "");
    call.op = op == "set" ? signals::ParameterOp::set : op == "get" ? signals::ParameterOp::get : signals::ParameterOp::list;
    if (m.contains("names")) call.names = m["names"].get<std::vector<std::string>>();
    if (m.contains("values")) call.values = m["values"].get<std::vector<double>>();
    json reply{{"type", "param"}, {"id", id}, {"client", client}, {"op", op}, {"service", call.service}};
    auto refuse_here = [&](const std::string& why) {
      reply["accepted"] = false;
      reply["message"] = why;
      server->send_to(client, text(reply));
    };
    if (op != "list" && op != "get" && op != "set") return refuse_here("unknown op '" + op + "' (list, get, set)");
    if (call.op == signals::ParameterOp::set && read_only) return refuse_here("the dashboard runs --read-only");
    const bool queued = param_work.push([&, client, call, reply](ParamClient& pc, ParamClient&) mutable {
      const ParamOutcome r = pc.call(call, duration_cast<milliseconds>(duration<double>(ack_timeout)));
      reply["accepted"] = r.status == ParamOutcome::Status::answered;
      reply["message"] = r.status == ParamOutcome::Status::answered ? "ok" : r.error;
      if (r.status == ParamOutcome::Status::refused) {
        reply["rule"] = std::string(r.refusal.rule.view());
        reply["name"] = std::string(r.refusal.name.view());
        reply["value_in_force"] = r.refusal.value;
      }
      if (call.op == signals::ParameterOp::set) {
        reply["names"] = call.names;
        reply["values"] = call.values;
      }
      json params = json::array();
      for (const auto& a : r.answers) {
        params.push_back({{"name", std::string(a.name.view())}, {"value", a.value}, {"unit", std::string(a.unit.view())},
                          {"min", a.min}, {"max", a.max}, {"default", a.default_value}, {"live", a.live},
                          {"sample", a.sample}, {"detail", std::string(a.detail.view())}});
      }
      reply["parameters"] = params;
      server->post([&, client, reply, set = call.op == signals::ParameterOp::set] {
        // Every open page shows a set's answer (as it shows every command's); list and get go back.
        if (set) server->broadcast(text(reply));
        else server->send_to(client, text(reply));
      });
    });
    if (!queued) refuse_here("too many parameter requests pending");
  };
  handle_message = [&](std::uint64_t client, const std::string& body) {
    const json m = json::parse(body, nullptr, false);
    if (!m.is_object()) return;
    if (m.value("type", "") == "param") return handle_param(client, m);
    if (m.value("type", "") != "command") return;
    const json id = m.contains("id") ? m["id"] : json();
    const std::string name = m.value("command", ""), argument = m.value("argument", "");
    auto refuse = [&](const std::string& why) {
      server->send_to(client, text({{"type", "ack"}, {"id", id}, {"client", client}, {"command", name}, {"argument", argument},
                                    {"accepted", false}, {"error", why}}));
    };
    if (read_only) return refuse("the dashboard runs --read-only");
    const auto kind = command_kind(name);
    if (!kind) return refuse("unknown command '" + name + "'");
    const bool needs_argument = *kind == signals::CommandKind::start || *kind == signals::CommandKind::select_plant;
    if (needs_argument == argument.empty()) return refuse("'" + name + "' " + (needs_argument ? "needs an argument" : "takes no argument"));
    if (!commands.push({client, id, *kind, name, argument})) refuse("too many commands pending");
  };
  try {
    server = std::make_unique<DashboardServer>(
        DashboardServerOptions{bind, static_cast<unsigned short>(port), token, web, static_cast<std::size_t>(queue), sndbuf}, handlers);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive dashboard: %s\n", e.what());
    return 1;
  }
  foxglove = std::make_unique<FoxgloveBridge>(*server, tc.domain, read_only, [&](std::function<void(ParamClient&)> work) {
    return param_work.push([work = std::move(work)](ParamClient&, ParamClient& fox) { work(fox); });
  });
  server->start();
  std::printf("hdrive dashboard: http://%s:%u/ (domain %u)\n", bind.c_str(), server->port(), tc.domain);
  std::fflush(stdout);

  std::thread command_thread([&] {
    OperatorClient client(participant);
    const auto wait = duration_cast<milliseconds>(duration<double>(ack_timeout));
    while (!commands.closed()) {
      auto r = commands.pop(milliseconds(200));
      if (!r) continue;
      json a{{"type", "ack"}, {"id", r->request_id}, {"client", r->client}, {"command", r->name}, {"argument", r->argument}};
      if (!client.wait_for_supervisor(wait)) {
        a["accepted"] = false;
        a["error"] = "no supervisor answered within " + std::to_string(ack_timeout) + " s";
      } else if (const auto ack = client.send(r->kind, r->argument, wait)) {
        a["accepted"] = ack->accepted;
        a["state"] = signals::name_of(ack->state);
        a["reason"] = std::string(ack->reason.view());
      } else {
        a["accepted"] = false;
        a["error"] = "no acknowledgement within " + std::to_string(ack_timeout) + " s";
      }
      server->post([&, a = std::move(a)] {
        view.acks.push_back(a);
        if (view.acks.size() > kAcksKept) view.acks.pop_front();
        server->broadcast(text(a));  // every open page shows every command's answer
      });
    }
  });

  std::thread param_thread([&] {
    const std::string pid = std::to_string(getpid());
    ParamClient page(participant, "hdrive dashboard (pid " + pid + ")");
    ParamClient fox(participant, "foxglove (dashboard " + pid + ")");
    while (!param_work.closed()) {
      if (auto work = param_work.pop(milliseconds(200))) (*work)(page, fox);
    }
  });

  {
    service::Subscriber<signals::Telemetry> telemetry(participant);
    service::Subscriber<signals::ServiceStatus> status(participant);
    service::Subscriber<signals::Event> events(participant);
    auto next_status = steady_clock::now();
    while (!runtime::stop_requested()) {
      std::this_thread::sleep_for(milliseconds(5));
      auto samples = std::make_shared<std::vector<signals::Telemetry>>();
      telemetry.take_each([&](const signals::Telemetry& s) { samples->push_back(s); });
      auto statuses = std::make_shared<std::vector<signals::ServiceStatus>>();
      status.take_each([&](const signals::ServiceStatus& s) { statuses->push_back(s); });
      auto new_events = std::make_shared<std::vector<signals::Event>>();
      events.take_each([&](const signals::Event& e) { new_events->push_back(e); });
      const bool status_due = steady_clock::now() >= next_status;
      if (status_due) next_status += milliseconds(500);
      if (samples->empty() && statuses->empty() && new_events->empty() && !status_due) continue;
      const auto receive_ns = static_cast<std::uint64_t>(duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count());
      server->post([&, samples, statuses, new_events, status_due, receive_ns] {
        if (!samples->empty()) {
          json rows = json::array();
          for (const auto& s : *samples) {
            rows.push_back(row_json(s));
            view.history.push_back(s);
          }
          while (!view.history.empty() &&
                 (view.history.size() > view.history_max || view.history.back().t - view.history.front().t > history)) {
            view.history.pop_front();
          }
          view.telemetry_samples += samples->size();
          // batch: consecutive per message, so a page sees any message it was not sent.
          server->broadcast(text({{"type", "telemetry"}, {"batch", ++view.telemetry_batches}, {"rows", rows}}));
          foxglove->telemetry(*samples, receive_ns);
        }
        for (const auto& s : *statuses) {
          view.services[s.service_id] = s;
          foxglove->status(s, receive_ns);
        }
        for (const auto& e : *new_events) {
          foxglove->event(e, receive_ns);
          json j = object_json(e);
          j["code_name"] = signals::event_code_name(e.code);
          view.events.push_back(j);
          if (view.events.size() > kEventsKept) view.events.pop_front();
          ++view.events_seen;
          server->broadcast(text({{"type", "event"}, {"event", j}}));
        }
        if (status_due) {
          server->broadcast(text(status_json()));
          for (const auto& c : server->clients()) {
            if (c.protocol != WsProtocol::dashboard) continue;  // a Foxglove client gets only its protocol
            server->send_to(c.id, text({{"type", "client"}, {"id", c.id}, {"sent", c.sent}, {"dropped", c.dropped}, {"queued", c.queued}}));
          }
        }
      });
    }
  }
  commands.close();
  param_work.close();
  command_thread.join();
  param_thread.join();
  // The exit summary: what each connected client was sent and what it lost (its drops alone).
  std::promise<std::vector<DashboardClientStats>> stats;
  server->post([&] { stats.set_value(server->clients()); });
  for (const auto& c : stats.get_future().get()) {
    std::printf("hdrive dashboard: client %llu %s (%s): %llu sent, %llu dropped, %zu queued\n",
                static_cast<unsigned long long>(c.id), c.peer.c_str(), c.protocol == WsProtocol::foxglove ? "foxglove" : "page",
                static_cast<unsigned long long>(c.sent), static_cast<unsigned long long>(c.dropped), c.queued);
  }
  server->stop();
  return 0;
}

}  // namespace hdrive::tool
