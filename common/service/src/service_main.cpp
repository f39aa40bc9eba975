#include "hdrive/service/service_main.h"

#include <exception>
#include <iostream>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/config_section.h"
#include "hdrive/service/graph_wiring.h"

namespace hdrive::service {

bool ServiceContext::stop_requested() const {
  if (!realtime_applied_) {
    realtime_applied_ = true;  // once, before the loop's first cycle: it prints, and mlockall faults pages in
    // Lockstep may place the loop thread elsewhere (lockstep_cpus); the housekeeping CPUs of the
    // middleware threads stay those of the real-time `cpus` (keep_off_loop_cpus in run_service).
    const runtime::RealtimeConfig rt = deployment.timing == Timing::lockstep ? runtime::for_lockstep(realtime) : realtime;
    const std::string refused = runtime::refusal_line(rt, runtime::apply_realtime(rt));
    if (!refused.empty()) std::cerr << "hdrive-" << name << ": " << refused << "\n";
  }
  if (heartbeat) heartbeat->beat();
  return runtime::stop_requested();
}

int run_service(const std::string& name, const std::string& summary, int argc, char** argv,
                const std::function<int(ServiceContext&)>& body,
                const std::function<void(DeploymentConfig&)>& adjust) {
  const std::string program = "hdrive-" + name;
  std::string config_path;
  transport::TransportFlags flags;
  cli::ArgParser p(program, summary);
  p.option("config", &config_path, "FILE", "deployment file (deploy/*.yaml; required)");
  // Applied after the file's transport section (below), in any position on the command line.
  transport::add_transport_flags(p, flags);
  p.epilog("Stops cleanly on SIGINT/SIGTERM. Exit codes: 0 stopped, 1 failed, 2 bad usage or configuration.");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  if (config_path.empty()) {
    std::cerr << program << ": --config FILE is required (e.g. deploy/sim-graph.yaml)\n";
    return 2;
  }

  ServiceContext ctx;
  ctx.name = name;
  try {
    ctx.deployment = load_deployment(config_path);
    // Precedence: transport < services.<name>.dds and its host's settings < HDRIVE_* < flags.
    ctx.deployment.transport = transport_for(ctx.deployment, name);
    transport::apply_transport_environment(ctx.deployment.transport);
    flags.apply(ctx.deployment.transport);
    if (adjust) adjust(ctx.deployment);
    // Lockstep: every writer keeps as deep a history as the logger's readers, so the plant
    // source may run the whole of it ahead of the logger (lockstep_log_window).
    if (ctx.deployment.timing == Timing::lockstep) deepen_histories(ctx.deployment);
    transport::validate(ctx.deployment.transport, config_path);
    // The in-memory backend reaches only this process: a service on it would wait for peers for ever.
    if (ctx.deployment.transport.vendor == transport::Vendor::memory)
      throw transport::ConfigError(config_path, "transport.dds",
                                   "memory delivers only inside one process (unit tests); a service needs cyclonedds or fastdds");
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }

  runtime::install_stop_handlers();
  if (const auto it = ctx.deployment.settings.find(name); it != ctx.deployment.settings.end()) {
    ctx.realtime = it->second.realtime;
  }
  // Started under chrt or by a SCHED_FIFO parent, the middleware's threads would inherit FIFO:
  // they start with SCHED_OTHER; only the loop thread gets ctx.realtime (stop_requested()).
  runtime::reset_to_normal_scheduling();
  if (const std::string problem = runtime::keep_off_loop_cpus(ctx.realtime.cpus); !problem.empty()) {
    std::cerr << program << ": warning: " << problem << "\n";
  }
  try {
    ctx.participant = std::make_unique<transport::Participant>(ctx.deployment.transport);
    ctx.status = std::make_unique<StatusReporter>(*ctx.participant, name);
    ctx.heartbeat = std::make_unique<LoopHeartbeat>();
    const int code = body(ctx);
    ctx.heartbeat->stop();
    ctx.status->set_lifecycle(signals::Lifecycle::finalized);
    ctx.status->stop();
    return code;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    if (ctx.status) {
      ctx.status->set_lifecycle(signals::Lifecycle::fault);
      ctx.status->stop();
    }
    return 1;
  }
}

}  // namespace hdrive::service
