// hdrive dashboard: attaches to the graph on a DDS domain like hdrive echo and serves one page
// (services/hdrive/dashboard/) with live plots of hdrive/telemetry, the service table, the event
// list and the operator commands. Three threads of its own, none in the graph's loops:
//   main:     polls the DDS readers every 5 ms and posts what it took to the I/O thread;
//   I/O:      the HTTP + WebSocket server (dashboard_server.h): state, JSON, per-client queues;
//   command:  sends queued operator commands through OperatorClient (as hdrive cmd) and posts
//             each answer back, so a command waiting for its ack never stalls the plots.
// It only reads DDS and sends operator commands; the supervisor checks them as it checks hdrive cmd.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "dashboard_server.h"
#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/stop_signal.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/reflect.h"
#include "operator_client.h"
#include "tool_transport.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

using namespace std::chrono;
using nlohmann::json;

template <typename Field>
json field_json(const Field& f) {
  if constexpr (signals::is_text_v<Field>) {
    return std::string(f.view());
  } else if constexpr (std::is_enum_v<Field>) {
    return static_cast<int>(f);
  } else {
    return f;
  }
}

template <typename T>
json object_json(const T& msg) {
  json o = json::object();
  signals::Reflect<T>::visit(msg, [&](const char* name, const char*, const char*, const auto& f) { o[name] = field_json(f); });
  return o;
}

/// A telemetry sample as an array in field order (the page gets the names once, in hello).
json row_json(const signals::Telemetry& msg) {
  json a = json::array();
  signals::Reflect<signals::Telemetry>::visit(msg, [&](const char*, const char*, const char*, const auto& f) { a.push_back(field_json(f)); });
  return a;
}

Message text(const json& j) { return std::make_shared<const std::string>(j.dump()); }

struct CommandRequest {
  std::uint64_t client = 0;
  json request_id;
  signals::CommandKind kind{};
  std::string name, argument;
};

/// The command thread: one command at a time, in order, like a person at hdrive cmd.
class CommandQueue {
 public:
  void push(CommandRequest r) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(r));
    }
    cv_.notify_one();
  }
  /// Waits up to `timeout` for a request; nullopt on timeout or once closed.
  std::optional<CommandRequest> pop(milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
    if (closed_ || queue_.empty()) return std::nullopt;
    CommandRequest r = std::move(queue_.front());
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
  std::deque<CommandRequest> queue_;
  bool closed_ = false;
};

/// What the page is shown; lives on the I/O thread.
struct View {
  std::deque<signals::Telemetry> history;
  std::size_t history_max = 0;
  std::map<std::uint32_t, signals::ServiceStatus> services;
  std::deque<json> events, acks;
  std::uint64_t telemetry_samples = 0, events_seen = 0;
};

constexpr std::size_t kEventsKept = 200;
constexpr std::size_t kAcksKept = 50;

}  // namespace

int dashboard(int argc, const char* const* argv) {
  std::vector<std::string> rest;
  const auto tc = tool_transport(argc, argv, rest);
  std::string bind = "127.0.0.1", token, web = HDRIVE_DASHBOARD_DIR;
  int port = 8080, queue = 256;
  double history = 30.0, ack_timeout = 5.0;
  bool read_only = false;
  cli::ArgParser p("hdrive dashboard",
                   "Serves a web page showing the graph on this domain live: plots of hdrive/telemetry, the\n"
                   "service table, the events, and buttons for the operator commands (sent as hdrive cmd sends\n"
                   "them, checked by the supervisor). Binds 127.0.0.1 unless --bind says otherwise; any other\n"
                   "address needs --token, which every request then carries (?token=T once, then a cookie).");
  p.option("port", &port, "N", "TCP port (default 8080; 0: any free port, printed)", 0, 65535);
  p.option("bind", &bind, "ADDR", "address to listen on (default 127.0.0.1)");
  p.option("token", &token, "T", "secret every request must carry (required off localhost)");
  p.option("web", &web, "DIR", "the page's files (default: the source tree's services/hdrive/dashboard)");
  p.option("history", &history, "S", "telemetry a newly opened page gets at once (default 30 s)", 0.0, 600.0);
  p.option("client-queue", &queue, "N", "messages queued per browser before its new ones are dropped (default 256)", 4, 100000);
  p.option("ack-timeout", &ack_timeout, "S", "how long a command waits for the supervisor's ack (default 5 s)", 0.1, 600.0);
  p.flag("read-only", &read_only, "no operator commands from the page");
  p.epilog(
      "Transport flags: --domain N  --peer ADDR (repeatable)  --multicast on|off  --interface IF\n"
      "  --partition P  --shm on|off|auto  --transport-config FILE; or HDRIVE_DOMAIN, ... (docs/transport.md).\n"
      "docs/dashboard.md describes the page and its protocol.");
  if (const auto r = parse_rest(p, rest); !r.run) return r.exit_code;
  if (!is_loopback_address(bind) && token.empty()) {
    std::fprintf(stderr, "hdrive dashboard: --bind %s is reachable from other hosts: give --token T\n", bind.c_str());
    return 2;
  }
  log::install_stop_handlers();
  transport::Participant participant(tc);
  View view;
  // Kept by time; the count bounds it at services.telemetry.rate's maximum, 1 kHz.
  view.history_max = static_cast<std::size_t>(history * 1000.0);
  json fields = json::array();
  const signals::Telemetry none{};
  signals::Reflect<signals::Telemetry>::visit(none, [&](const char* name, const char* unit, const char* what, const auto&) {
    fields.push_back({{"name", name}, {"unit", unit}, {"description", what}});
  });
  CommandQueue commands;
  std::unique_ptr<DashboardServer> server;
  auto status_json = [&] {
    json services = json::array();
    for (const auto& [id, s] : view.services) services.push_back(object_json(s));
    return json{{"type", "status"}, {"services", services}, {"telemetry_samples", view.telemetry_samples}};
  };
  DashboardServer::Handlers handlers;
  std::function<void(std::uint64_t, const std::string&)> handle_command;
  handlers.on_connect = [&] {
    json rows = json::array();
    for (const auto& s : view.history) rows.push_back(row_json(s));
    json hello{{"type", "hello"},
               {"domain", tc.domain},
               {"commands", !read_only},
               {"telemetry_fields", fields},
               {"history", rows},
               {"events", json(view.events)},
               {"acks", json(view.acks)}};
    return std::vector<Message>{text(hello), text(status_json())};
  };
  handlers.on_message = [&](std::uint64_t client, const std::string& body) {
    try {
      handle_command(client, body);
    } catch (const json::exception&) {  // a field of the wrong type: not a command
    }
  };
  handle_command = [&](std::uint64_t client, const std::string& body) {
    const json m = json::parse(body, nullptr, false);
    if (!m.is_object() || m.value("type", "") != "command") return;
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
    commands.push({client, id, *kind, name, argument});
  };
  try {
    server = std::make_unique<DashboardServer>(
        DashboardServerOptions{bind, static_cast<unsigned short>(port), token, web, static_cast<std::size_t>(queue)}, handlers);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive dashboard: %s\n", e.what());
    return 1;
  }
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
        a["state"] = nodes::state_name(ack->state);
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

  {
    service::Subscriber<signals::Telemetry> telemetry(participant);
    service::Subscriber<signals::ServiceStatus> status(participant);
    service::Subscriber<signals::Event> events(participant);
    auto next_status = steady_clock::now();
    while (!log::stop_requested()) {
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
      server->post([&, samples, statuses, new_events, status_due] {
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
          server->broadcast(text({{"type", "telemetry"}, {"rows", rows}}));
        }
        for (const auto& s : *statuses) view.services[s.service_id] = s;
        for (const auto& e : *new_events) {
          json j = object_json(e);
          view.events.push_back(j);
          if (view.events.size() > kEventsKept) view.events.pop_front();
          ++view.events_seen;
          server->broadcast(text({{"type", "event"}, {"event", j}}));
        }
        if (status_due) {
          server->broadcast(text(status_json()));
          for (const auto& c : server->clients()) {
            server->send_to(c.id, text({{"type", "client"}, {"id", c.id}, {"sent", c.sent}, {"dropped", c.dropped}, {"queued", c.queued}}));
          }
        }
      });
    }
  }
  commands.close();
  command_thread.join();
  server->stop();
  return 0;
}

}  // namespace hdrive::tool
