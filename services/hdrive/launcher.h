// Starts the services a deployment file lists (all of them, or those placed on one host with
// --host NAME) as child processes, prefixes their output with
// the service name, and stops them all cleanly on a stop request or when one fails (saying which
// and why). A tool service (services.dashboard: `hdrive dashboard --config FILE`) that stops is
// reported, not fatal: the graph runs on without it. Starts RouDi first when shared memory is
// wanted and none runs. When the RouDi it started dies in a real-time graph, it stops every
// service (amplifiers off), starts RouDi again and restarts the graph, the logger into a new
// file (docs/deployment.md "RouDi dies").
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

#include "hdrive/service/deployment.h"

namespace hdrive::tool {

struct LaunchOptions {
  std::string config_path;
  std::vector<std::string> forwarded;  ///< transport flags passed on to every service
  std::string bin_dir;                 ///< where hdrive-<name> binaries are
  double stop_timeout = 5.0;           ///< [s] SIGTERM -> SIGKILL
  std::string host{};                  ///< hosts: entry to start; "" = every service here
};

class Launcher {
 public:
  Launcher(service::DeploymentConfig deployment, LaunchOptions options);
  ~Launcher();
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  /// Starts RouDi if needed and every listed service (of options.host when set); throws
  /// std::runtime_error (or service::ConfigError for an unknown host) on failure.
  void start();
  /// Supervises until a stop is requested (SIGINT/SIGTERM via hdrive/runtime/stop_signal.h), a
  /// service fails, or (lockstep) the plant source finished its run. Returns the exit code:
  /// 0 stopped or completed, 1 a service failed. Always stops every child before returning.
  /// A RouDi this launcher started that dies, or stops reading its socket for kRoudiStuckSeconds
  /// (iceoryx 2.0's wedge: it waits for good on a mutex a killed client held), is recovered up
  /// to kMaxRoudiRestarts times: a stuck one is killed first.
  int supervise();

  static constexpr int kMaxRoudiRestarts = 3;
  static constexpr double kRoudiStuckSeconds = 3.0;

 private:
  struct Child {
    std::string name;
    pid_t pid = -1;
    int out_fd = -1;
    std::string pending;  // partial output line
    bool running = false;
    int status = 0;
    std::vector<std::string> env;  // NAME=value added to the launcher's environment
    bool outlived = false;         // a tool service (dashboard) that stopped; the graph ran on
  };
  void spawn(Child& c, const std::vector<std::string>& argv);
  void start_services();
  void restart_after_roudi(const std::string& what);
  bool roudi_stuck_too_long(double now);
  void pump_output(int timeout_ms);
  bool reap();  // true when some child exited
  void stop_all();
  void ensure_roudi();

  service::DeploymentConfig deployment_;
  LaunchOptions options_;
  std::vector<Child> children_;
  pid_t roudi_ = -1;
  int roudi_restarts_ = 0;
  double roudi_stuck_since_ = -1.0;  // [s] monotonic, while our RouDi's socket stays full
  double roudi_checked_at_ = 0.0;
  std::string restart_note_;  // for the restarted logger's _meta launch_note
  std::vector<int> housekeeping_;  // CPUs of every child but the loop threads (runtime/realtime.h)
};

/// The log file of the graph restarted for the n-th time: run.db -> run.restart-n.db.
[[nodiscard]] std::string restart_log_path(const std::string& log_path, int n);

/// Locates the data folder's deploy/roudi.toml (runtime/data_dir.h), or "" when absent.
[[nodiscard]] std::string roudi_config_path();

}  // namespace hdrive::tool
