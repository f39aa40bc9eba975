// hdrive launch | status | echo | cmd: the graph's operator tools. They work against any graph
// on the same DDS domain, from any terminal (transport flags select the domain and discovery).
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <thread>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/nodes/supervisor_node.h"
#include "hdrive/runtime/data_dir.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/deployment.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/signals/reflect.h"
#include "launcher.h"
#include "operator_client.h"
#include "subcommands.h"
#include "tool_transport.h"

namespace hdrive::tool {

using namespace std::chrono;

void add_tool_transport(cli::ArgParser& p, transport::TransportFlags& flags) {
  transport::add_transport_flags(p, flags, /*config_file_flag=*/true);
}

std::optional<transport::TransportConfig> tool_transport(const cli::ArgParser& p, const transport::TransportFlags& flags) {
  try {
    transport::TransportConfig c = flags.resolve();
    if (std::getenv("HDRIVE_SHM") == nullptr && !flags.has("--shm")) c.shm = transport::ShmMode::off;
    return c;
  } catch (const std::exception& e) {
    std::cerr << p.program() << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

namespace {

// A fault stands out in the table.
const char* lifecycle_name(signals::Lifecycle l) { return l == signals::Lifecycle::fault ? "FAULT" : signals::name_of(l); }

template <typename Field>
void print_field(const char* name, const char* unit, const Field& f) {
  if constexpr (std::is_same_v<Field, double>) {
    std::printf("  %-14s %.9g %s\n", name, f, unit);
  } else if constexpr (signals::is_text_v<Field>) {
    std::printf("  %-14s \"%s\"\n", name, std::string(f.view()).c_str());
  } else if constexpr (std::is_enum_v<Field>) {
    std::printf("  %-14s %d\n", name, static_cast<int>(f));
  } else {
    std::printf("  %-14s %llu\n", name, static_cast<unsigned long long>(f));
  }
}

template <typename T>
int echo_topic(transport::Participant& participant, double rate, int count, double timeout) {
  service::Subscriber<T> sub(participant);
  const auto tick = duration<double>(1.0 / rate);
  auto last_data = steady_clock::now();
  int printed = 0;
  T msg{};
  while (!runtime::stop_requested() && (count <= 0 || printed < count)) {
    std::this_thread::sleep_for(tick);
    if (!sub.take_latest(msg)) {
      if (timeout > 0 && steady_clock::now() - last_data > duration<double>(timeout)) {
        std::fprintf(stderr, "hdrive echo: no sample on %s for %.0f s (is the graph running on this domain?)\n",
                     std::string(signals::Reflect<T>::topic).c_str(), timeout);
        return 1;
      }
      continue;
    }
    last_data = steady_clock::now();
    std::printf("%s\n", std::string(signals::Reflect<T>::topic).c_str());
    signals::Reflect<T>::visit(msg, [](const char* name, const char* unit, const char*, const auto& f) {
      print_field(name, unit, f);
    });
    std::fflush(stdout);
    ++printed;
  }
  return 0;
}

}  // namespace

int launch(int argc, const char* const* argv) {
  std::string file, host;
  transport::TransportFlags flags;
  cli::ArgParser p("hdrive launch",
                   "Starts RouDi if needed and every service the deployment file lists, as child processes\n"
                   "with their output prefixed by service name. Stops them all on Ctrl-C, or when one fails\n"
                   "(saying which and why, exit code 1). In lockstep the graph ends when the run is complete.\n"
                   "With --host NAME only the services the file places on host NAME start (docs/deployment.md).");
  p.positional("FILE", &file, "deployment file (deploy/*.yaml)");
  p.option("host", &host, "NAME", "start only this host's part (a key of the file's hosts: section)");
  // The file's transport section is the graph's: no --transport-config. The flags go on to every service.
  transport::add_transport_flags(p, flags);
  p.epilog("The transport options are passed on to every service it starts.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  service::DeploymentConfig d;
  try {
    d = service::load_deployment(file);
    transport::apply_transport_environment(d.transport);
    flags.apply(d.transport);
    (void)service::services_on(d, host);  // unknown host: a configuration error, before anything starts
  } catch (const std::exception& e) {
    std::cerr << "hdrive launch: " << e.what() << "\n";
    return 2;
  }
  runtime::install_stop_handlers();
  LaunchOptions options{file, flags.args(), runtime::executable_dir(), 5.0, host};
  Launcher launcher(d, options);
  try {
    launcher.start();
  } catch (const std::exception& e) {
    std::cerr << "hdrive launch: " << e.what() << "\n";
    return 1;
  }
  return launcher.supervise();
}

int status(int argc, const char* const* argv) {
  transport::TransportFlags flags;
  double listen = 1.5;
  cli::ArgParser p("hdrive status", "Lists the services running on the domain: lifecycle, loop statistics, faults.");
  p.option("listen", &listen, "S", "how long to listen (default 1.5 s)", 0.1, 60.0);
  add_tool_transport(p, flags);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const auto tc = tool_transport(p, flags);
  if (!tc) return 2;
  transport::Participant participant(*tc);
  const auto all = collect_status(participant, duration_cast<milliseconds>(duration<double>(listen)));
  if (all.empty()) {
    std::fprintf(stderr, "hdrive status: no service answered on domain %u within %.1f s\n", tc->domain, listen);
    return 1;
  }
  std::printf("%-11s %-12s %-13s %10s %8s %11s %11s  %-24s %s\n", "service", "host", "lifecycle", "cycles", "overruns",
              "period", "exec max", "fault", "detail");
  for (const auto& s : all) {
    // The fault's name from the one table of codes (signals/event_codes.h), its number beside.
    const std::string fault = s.fault_code == 0 ? "-"
                                                : std::string(signals::event_code_name(s.fault_code)) + " (" +
                                                      std::to_string(s.fault_code) + ")";
    std::printf("%-11s %-12s %-13s %10llu %8llu %9.1fus %9.1fus  %-24s %s\n", std::string(s.name.view()).c_str(),
                std::string(s.host.view()).c_str(), lifecycle_name(s.lifecycle),
                static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.overruns),
                s.period_mean * 1e6, s.exec_max * 1e6, fault.c_str(), std::string(s.detail.view()).c_str());
  }
  return 0;
}

int echo(int argc, const char* const* argv) {
  transport::TransportFlags flags;
  std::string topic;
  double rate = 2.0, timeout = 10.0;
  int count = 0;
  cli::ArgParser p("hdrive echo", "Prints the newest sample of a topic as text, at a rate a person can read.");
  p.positional("TOPIC", &topic, "topic, e.g. hdrive/measured_state or measured_state (see docs/topics.md)");
  p.option("rate", &rate, "HZ", "samples printed per second (default 2)", 0.01, 100.0);
  p.option("count", &count, "N", "stop after N samples (default: until Ctrl-C)", 0, 1000000);
  p.option("timeout", &timeout, "S", "give up after S seconds without a sample (0: never; default 10)", 0.0, 86400.0);
  add_tool_transport(p, flags);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const auto tc = tool_transport(p, flags);
  if (!tc) return 2;
  runtime::install_stop_handlers();
  transport::Participant participant(*tc);
  int code = -1;
  signals::for_each_message([&]<typename T>() {
    if (code == -1 && (topic == signals::Reflect<T>::topic || topic == signals::table_name(signals::Reflect<T>::topic))) {
      code = echo_topic<T>(participant, rate, count, timeout);
    }
  });
  if (code == -1) {
    std::string known;
    signals::for_each_message([&]<typename T>() { known += " " + std::string(signals::Reflect<T>::topic); });
    std::fprintf(stderr, "hdrive echo: unknown topic '%s' (known:%s)\n", topic.c_str(), known.c_str());
    return 2;
  }
  return code;
}

int cmd(int argc, const char* const* argv) {
  transport::TransportFlags flags;
  std::string what, argument;
  double timeout = 5.0;
  cli::ArgParser p("hdrive cmd",
                   "Sends an operator command to the supervisor and prints its acknowledgement.\n"
                   "COMMAND: enable | disable | hold | start EXPERIMENT | stop | estop | reset | select-plant sim|hardware\n"
                   "Exit code 0 when carried out, 1 when refused or unanswered, 2 for bad usage.");
  p.positional("COMMAND", &what, "the command");
  p.positional("ARGUMENT", &argument, "experiment (periodic, constant) or plant (sim, hardware)", false);
  p.option("timeout", &timeout, "S", "how long to wait for the supervisor and its ack (default 5 s)", 0.1, 600.0);
  add_tool_transport(p, flags);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const auto tc = tool_transport(p, flags);
  if (!tc) return 2;
  const auto kind = command_kind(what);
  if (!kind) {
    std::fprintf(stderr, "hdrive cmd: unknown command '%s' (enable, disable, hold, start, stop, estop, reset, select-plant)\n", what.c_str());
    return 2;
  }
  const bool needs_argument = *kind == signals::CommandKind::start || *kind == signals::CommandKind::select_plant;
  if (needs_argument != !argument.empty()) {
    std::fprintf(stderr, "hdrive cmd: '%s' %s\n", what.c_str(), needs_argument ? "needs an argument" : "takes no argument");
    return 2;
  }
  transport::Participant participant(*tc);
  OperatorClient client(participant);
  const auto wait = duration_cast<milliseconds>(duration<double>(timeout));
  if (!client.wait_for_supervisor(wait)) {
    std::fprintf(stderr, "hdrive cmd: no supervisor on domain %u answered within %.1f s (is the graph running?)\n", tc->domain, timeout);
    return 1;
  }
  const auto ack = client.send(*kind, argument, wait);
  if (!ack) {
    std::fprintf(stderr, "hdrive cmd: no acknowledgement within %.1f s\n", timeout);
    return 1;
  }
  std::printf("%s: %s\n", ack->accepted ? "accepted" : "refused", std::string(ack->reason.view()).c_str());
  return ack->accepted ? 0 : 1;
}

}  // namespace hdrive::tool
