// What every service's main does before and after its loop: parse the command line (--config,
// transport flags, --help), load the deployment file, install the SIGINT/SIGTERM handlers, create
// the participant, apply the real-time settings to the loop thread, and (under systemd) report
// readiness and watchdog pings for the loop (sd_notify.h). A service main is then a few lines:
//
//   return hdrive::service::run_service("servo", "summary", argc, argv, [](ServiceContext& ctx) {
//     ServoService s(ctx); return s.run(); });
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "hdrive/service/deployment.h"
#include "hdrive/service/sd_notify.h"
#include "hdrive/service/status_reporter.h"
#include "hdrive/transport/participant.h"

namespace hdrive::service {

struct ServiceContext {
  std::string name;
  DeploymentConfig deployment;
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<StatusReporter> status;
  std::unique_ptr<LoopHeartbeat> heartbeat;  ///< systemd READY=1 / WATCHDOG=1 (sd_notify.h)
  /// services.<name>.realtime. The process starts with SCHED_OTHER (whatever it was started
  /// with), so the middleware's threads, created with the participant and the endpoints, keep
  /// it; the first stop_requested() call applies this to the calling thread: the loop thread,
  /// once its endpoints exist (docs/deployment.md "Real-time settings").
  runtime::RealtimeConfig realtime{};
  /// True once SIGINT/SIGTERM arrived: the loop should finish its cycle and return. Every loop
  /// calls this once per iteration, so it is also the loop's heartbeat: the first call means
  /// "the loop runs" (real-time settings, READY=1), later calls keep the watchdog pings going.
  [[nodiscard]] bool stop_requested() const;

 private:
  mutable bool realtime_applied_ = false;
};

/// Runs a service: returns the process exit code (0 clean stop, 1 runtime failure, 2 usage or
/// configuration error). `body` runs the loop and returns the exit code.
/// `adjust` may change the settings of this one process (its transport above all) before its participant is
/// created (e.g. the logger's deeper reader histories).
int run_service(const std::string& name, const std::string& summary, int argc, char** argv,
                const std::function<int(ServiceContext&)>& body,
                const std::function<void(DeploymentConfig&)>& adjust = {});

}  // namespace hdrive::service
