// hdrive demo: the main job. Launches the service graph on the simulator, runs the periodic
// experiment of section 4.2 through it, stops the graph, writes DIR/run.db and the plots, and
// prints the summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <unistd.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/log/log_reader.h"
#include "hdrive/log/run_quality.h"
#include "hdrive/runtime/data_dir.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/runtime/process.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/deployment.h"
#include "hdrive/sim/run_summary.h"
#include "launcher.h"
#include "operator_client.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

using namespace std::chrono;
namespace fs = std::filesystem;

/// deploy/sim-graph.yaml with the demo's choices, written to DIR/graph.yaml.
std::string write_graph_file(const std::string& dir, double duration, bool lockstep, const std::string& experiment,
                             bool realtime) {
  const std::string base = runtime::data_path("deploy/sim-graph.yaml");
  YAML::Node root = YAML::LoadFile(base);
  root["graph"]["timing"] = lockstep ? "lockstep" : "realtime";
  root["graph"]["duration"] = duration;
  root["graph"]["experiment"] = experiment;
  root["services"]["logger"]["out"] = fs::absolute(fs::path(dir) / "run.db").string();
  root["services"]["logger"]["overwrite"] = true;
  if (!realtime) {
    for (auto service : root["services"]) service.second.remove("realtime");
  }
  if (root["services"]["sim"]["params"]) {
    root["services"]["sim"]["params"] =
        fs::absolute(fs::path(base).parent_path() / root["services"]["sim"]["params"].as<std::string>()).lexically_normal().string();
  }
  const std::string path = (fs::path(dir) / "graph.yaml").string();
  std::ofstream out(path);
  out << "# Written by hdrive demo from deploy/sim-graph.yaml\n" << root << "\n";
  return path;
}

int run_plots(const std::string& db, const std::string& dir) {
  runtime::ExitStatus s;
  try {
    s = runtime::run({runtime::executable_dir() + "/hdrive", "log", "plot", db, "--out", dir});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive demo: cannot start hdrive log plot: %s\n", e.what());
    return 1;
  }
  if (s.success()) return 0;
  std::fprintf(stderr, "hdrive demo: hdrive log plot ended with %s%s\n", runtime::describe(s).c_str(),
               s.exited && s.code == 127 ? " (could not run it)" : "");
  return 1;
}

/// Realtime: enable and start the experiment, wait for it to end. False on a refusal or timeout.
/// The supervisor's newest status (hdrive/status, 10 Hz): its detail is the state name
/// (idle, hold, running) or the latched fault. The demo watches this instead of the per-cycle
/// supervisor telemetry: as a reader off the graph's iceoryx it would make the supervisor write
/// every telemetry sample to DDS on its loop thread.
bool latest_supervisor_status(service::Subscriber<signals::ServiceStatus>& status, signals::ServiceStatus& out) {
  bool got = false;
  status.take_each([&](const signals::ServiceStatus& s) {
    if (std::string_view(s.name.view()) == "supervisor") {
      out = s;
      got = true;
    }
  });
  return got;
}

bool operate(transport::Participant& participant, const std::string& experiment, double length) {
  OperatorClient client(participant);
  if (!client.wait_for_supervisor(seconds(30))) {
    std::fprintf(stderr, "hdrive demo: the supervisor did not come up within 30 s\n");
    return false;
  }
  service::Subscriber<signals::ServiceStatus> status(participant);
  // The plant source starts once its readers are matched; wait until the supervisor's loop runs.
  signals::ServiceStatus st;
  const auto up_deadline = steady_clock::now() + seconds(30);
  while (!latest_supervisor_status(status, st) || st.cycles == 0) {
    if (steady_clock::now() > up_deadline || runtime::stop_requested()) {
      std::fprintf(stderr, "hdrive demo: the supervisor handled no sample within 30 s (is the simulator running?)\n");
      return false;
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  for (const auto& [kind, arg] : {std::pair{signals::CommandKind::enable, std::string()},
                                  std::pair{signals::CommandKind::start, experiment}}) {
    const auto ack = client.send(kind, arg, seconds(5));
    if (!ack || !ack->accepted) {
      std::fprintf(stderr, "hdrive demo: %s\n", ack ? std::string(ack->reason.view()).c_str() : "no acknowledgement");
      return false;
    }
    std::printf("hdrive demo: %s\n", std::string(ack->reason.view()).c_str());
  }
  // start was accepted, so the supervisor runs now; the experiment is over when it is back in hold.
  const auto started = steady_clock::now();
  const auto deadline = started + duration<double>(length + 30.0);
  auto next_progress = started + seconds(5);
  while (!runtime::stop_requested() && steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(50));
    if (!latest_supervisor_status(status, st)) continue;
    const std::string_view detail = st.detail.view();
    if (st.fault_code != 0 || st.lifecycle == signals::Lifecycle::fault) {
      std::fprintf(stderr, "hdrive demo: the supervisor reports a fault: %.*s\n", static_cast<int>(detail.size()), detail.data());
      return false;
    }
    if (detail == "hold") return true;
    if (steady_clock::now() > next_progress) {
      std::printf("hdrive demo: %.0f s, supervisor %.*s, %llu samples\n", duration<double>(steady_clock::now() - started).count(),
                  static_cast<int>(detail.size()), detail.data(), static_cast<unsigned long long>(st.cycles));
      std::fflush(stdout);
      next_progress += seconds(5);
    }
  }
  std::fprintf(stderr, "hdrive demo: the experiment did not end in time\n");
  return false;
}

}  // namespace

int demo(int argc, const char* const* argv) {
  std::string out = "demo-out", experiment = "periodic";
  double duration = 20.0;
  bool lockstep = false, no_realtime = false;
  cli::ArgParser p("hdrive demo",
                   "The main job: launches the service graph on the simulator (RouDi, sim, servo, supervisor,\n"
                   "logger), runs the periodic experiment of section 4.2 through it, stops the graph, writes\n"
                   "DIR/run.db and the report's figures as PNG files, and prints a summary.");
  p.option("duration", &duration, "S", "experiment length in seconds (default 20)", 0.1, 3600.0);
  p.option("out", &out, "DIR", "output directory (default demo-out)");
  p.choice("experiment", &experiment, {"periodic", "constant"}, "experiment (default periodic)");
  p.flag("lockstep", &lockstep, "deterministic, as fast as the processes allow, instead of real time at 2 kHz");
  p.flag("no-realtime", &no_realtime, "every service SCHED_OTHER (drops the realtime: sections of deploy/sim-graph.yaml)");
  // As hdrive launch: the flags go on to every service (the graph file is written here, no --transport-config).
  transport::TransportFlags flags;
  transport::add_transport_flags(p, flags);
  p.epilog("The transport options are passed on to every service.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  transport::TransportConfig tc;
  try {
    tc = flags.resolve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hdrive demo: %s\n", e.what());
    return 2;
  }
  const std::vector<std::string> forwarded = flags.args();

  fs::create_directories(out);
  const std::string graph = write_graph_file(out, duration, lockstep, experiment, !no_realtime);
  service::DeploymentConfig d = service::load_deployment(graph);
  d.transport = tc;
  runtime::install_stop_handlers();
  std::printf("hdrive demo: %s %s experiment, %.1f s, graph %s\n", lockstep ? "lockstep" : "real-time",
              experiment.c_str(), duration, graph.c_str());
  const double wall0 = runtime::monotonic_now();
  Launcher launcher(d, {graph, forwarded, runtime::executable_dir(), 5.0});
  launcher.start();
  int graph_code = 0;
  std::thread supervisor([&] { graph_code = launcher.supervise(); });
  bool ok = true;
  if (!lockstep) {
    // DDS only: this process hosts the graph's RouDi (the launcher), and stopping RouDi signals
    // every iceoryx client and waits for it to go.
    transport::TransportConfig client_tc = tc;
    client_tc.shm = transport::ShmMode::off;
    transport::Participant participant(client_tc);
    ok = operate(participant, experiment, duration);
    runtime::request_stop();
  }
  supervisor.join();
  const double wall = runtime::monotonic_now() - wall0;
  const std::string db = (fs::path(d.log_path)).string();
  if (!ok || graph_code != 0) {
    std::fprintf(stderr, "hdrive demo: the run failed (graph exit code %d); the log so far is %s\n", graph_code, db.c_str());
    return 1;
  }
  const log::LogReader reader(db);
  std::printf("hdrive demo: graph ran %.1f s wall\n%s", wall, sim::format_summary(sim::summarize(reader)).c_str());
  const auto gaps = reader.meta("sequence_gaps");
  log::QualityOptions quality;
  quality.current_limit = logged_current_limit(reader);
  std::printf("%s", log::format_quality(log::run_quality(log::read_quality_tables(reader), quality)).c_str());
  std::printf("log                %s (%s sequence gaps)\n", db.c_str(), gaps ? gaps->c_str() : "?");
  std::fflush(stdout);  // the summary before anything the plotting child prints
  if (run_plots(db, out) != 0) {
    std::fprintf(stderr, "hdrive demo: plotting failed (see above); the log is complete\n");
    return 1;
  }
  std::printf("plots              %s/states.png, errors_currents.png, servo_errors.png\n", out.c_str());
  return 0;
}

}  // namespace hdrive::tool
