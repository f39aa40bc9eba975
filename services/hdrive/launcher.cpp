#include "launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "hdrive/runtime/data_dir.h"
#include "hdrive/runtime/process.h"
#include "hdrive/runtime/realtime.h"
#include "hdrive/runtime/stop_signal.h"
#include "hdrive/transport/roudi.h"

namespace hdrive::tool {
namespace {

std::string describe_status(int status) { return runtime::describe(runtime::exit_status(status)); }

}  // namespace

std::string roudi_config_path() {
  try {
    const std::string p = runtime::data_path("deploy/roudi.toml");
    return std::filesystem::exists(p) ? p : "";
  } catch (const std::runtime_error&) {  // no data folder: the caller says RouDi's config is missing
    return "";
  }
}

Launcher::Launcher(service::DeploymentConfig deployment, LaunchOptions options)
    : deployment_(std::move(deployment)), options_(std::move(options)) {}

Launcher::~Launcher() { stop_all(); }

namespace {

void pin_process(const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) CPU_SET(cpu, &set);
  (void)sched_setaffinity(0, sizeof set, &set);
}

/// RouDi's scheduling (docs/deployment.md "Real-time settings"): SCHED_FIFO kRoudiPriority off the
/// loop CPUs (CPU 0 when no loop CPU is configured, on a machine with more than one); unchanged
/// where refused.
constexpr int kRoudiPriority = 85;
void set_roudi_policy(const std::vector<int>& housekeeping) {
  const sched_param fifo{kRoudiPriority};
  if (sched_setscheduler(0, SCHED_FIFO, &fifo) != 0) {
    const sched_param normal{};
    (void)sched_setscheduler(0, SCHED_OTHER, &normal);
  }
  if (!housekeeping.empty()) {
    pin_process(housekeeping);
  } else if (sysconf(_SC_NPROCESSORS_ONLN) > 1) {
    pin_process({0});
  }
}

/// Every loop CPU a service on `host` is pinned to.
std::vector<int> loop_cpus(const service::DeploymentConfig& d, const std::string& host) {
  std::vector<int> cpus;
  for (const auto& name : service::services_on(d, host)) {
    const auto it = d.settings.find(name);
    if (it == d.settings.end()) continue;
    for (int cpu : it->second.realtime.cpus) {
      if (std::find(cpus.begin(), cpus.end(), cpu) == cpus.end()) cpus.push_back(cpu);
    }
  }
  return cpus;
}

}  // namespace

void Launcher::spawn(Child& c, const std::vector<std::string>& argv) {
  runtime::SpawnOptions options;
  options.capture = true;
  options.own_process_group = true;  // Ctrl-C reaches the launcher only; it stops the children in order
  options.env = c.env;
  options.in_child = [&] {
    // Children start with SCHED_OTHER whatever the launcher runs with (chrt): services set their
    // loop thread only. RouDi gets FIFO above the loops, off the loop CPU, where permitted:
    // iceoryx 2.0's discovery locks each publisher port's (non-PI) mutex that publish() takes
    // too, so a RouDi preempted while holding it stalls a loop (docs/deployment.md).
    // Every other thread of the graph (middleware, logger, tools) stays off the loop CPUs.
    if (c.name == "roudi") {
      set_roudi_policy(housekeeping_);
    } else {
      const sched_param normal{};
      (void)sched_setscheduler(0, SCHED_OTHER, &normal);
      if (!housekeeping_.empty()) pin_process(housekeeping_);
    }
  };
  const runtime::Spawned s = runtime::spawn(argv, options);
  fcntl(s.out_fd, F_SETFL, O_NONBLOCK);
  c.pid = s.pid;
  c.out_fd = s.out_fd;
  c.running = true;
}

void Launcher::ensure_roudi() {
  // On one machine (no --host) a RouDi serves every host entry that may use shared memory.
  transport::ShmMode shm = transport::ShmMode::off;
  bool system_roudi = false;
  if (deployment_.hosts.empty()) {
    shm = deployment_.transport.shm;
  }
  for (const auto& h : deployment_.hosts) {
    if (!options_.host.empty() && h.name != options_.host) continue;
    const auto here = service::services_on(deployment_, h.name);
    // The dashboard runs on UDP (transport_for): a host with nothing else needs no RouDi.
    if (std::all_of(here.begin(), here.end(), [](const std::string& n) { return service::is_tool_service(n); })) continue;
    const auto mode = service::shm_on_host(deployment_, h.name);
    if (mode == transport::ShmMode::off) continue;
    if (shm != transport::ShmMode::on) shm = mode;
    system_roudi = system_roudi || h.roudi == service::RoudiProvider::system;
  }
  if (shm == transport::ShmMode::off) return;
  if (transport::roudi_reachable(deployment_.transport.roudi_socket)) {
    // A stuck RouDi: the services' own check reports it (shm: on fails, auto falls back to UDP).
    if (transport::roudi_stuck(deployment_.transport.roudi_socket))
      std::fprintf(stderr, "hdrive launch: %s\n",
                   transport::roudi_stuck_message(deployment_.transport.roudi_socket, roudi_config_path()).c_str());
    return;
  }
  if (system_roudi) {  // RouDi is systemd's job here (deploy/systemd/iox-roudi.service)
    const std::string problem = deployment_.path + ": hosts." + options_.host + ".roudi: system, but no RouDi answers on " +
                                deployment_.transport.roudi_socket + " (systemctl start iox-roudi)";
    if (shm == transport::ShmMode::on) throw std::runtime_error(problem);
    std::fprintf(stderr, "hdrive launch: %s: services run without shared memory\n", problem.c_str());
    return;
  }
  const std::string config = roudi_config_path();
  if (access("/usr/bin/iox-roudi", X_OK) != 0 || config.empty()) {
    if (deployment_.transport.shm == transport::ShmMode::on) {
      throw std::runtime_error("shared memory is configured (transport.shm: on) but iox-roudi is not installed "
                               "(Debian package iceoryx; scripts/setup installs it)");
    }
    std::fprintf(stderr, "hdrive launch: no RouDi and none to start: services run without shared memory\n");
    return;
  }
  Child roudi;
  roudi.name = "roudi";
  spawn(roudi, {"/usr/bin/iox-roudi", "-c", config});
  roudi_ = roudi.pid;
  children_.push_back(std::move(roudi));
  for (int i = 0; i < 100 && !transport::roudi_reachable(deployment_.transport.roudi_socket); ++i) {
    pump_output(50);
  }
  if (!transport::roudi_reachable(deployment_.transport.roudi_socket)) {
    throw std::runtime_error("started iox-roudi but it does not answer on " + deployment_.transport.roudi_socket);
  }
  std::fprintf(stderr, "hdrive launch: started RouDi (%s)\n", config.c_str());
}

std::string restart_log_path(const std::string& log_path, int n) {
  const std::filesystem::path p(log_path);
  const std::string tag = ".restart-" + std::to_string(n);
  return (p.parent_path() / (p.stem().string() + tag + p.extension().string())).string();
}

void Launcher::start() {
  if (service::services_on(deployment_, options_.host).empty())
    throw std::runtime_error("host '" + options_.host + "' runs no service in " + deployment_.path);
  housekeeping_ = runtime::housekeeping_cpus(loop_cpus(deployment_, options_.host),
                                             static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  if (!housekeeping_.empty()) pin_process(housekeeping_);  // the launcher's own threads too
  ensure_roudi();
  start_services();
}

void Launcher::start_services() {
  for (const auto& name : service::services_on(deployment_, options_.host)) {
    Child c;
    c.name = name;
    if (name == "logger" && roudi_restarts_ > 0) {  // never over the log of the graph before
      c.env = {"HDRIVE_LOG_OUT=" + restart_log_path(deployment_.log_path, roudi_restarts_), "HDRIVE_LOG_NOTE=" + restart_note_};
    }
    // A tool of the graph (the dashboard) is the hdrive subcommand of that name, given the file.
    std::vector<std::string> argv = service::is_tool_service(name)
                                        ? std::vector<std::string>{options_.bin_dir + "/hdrive", name, "--config", options_.config_path}
                                        : std::vector<std::string>{options_.bin_dir + "/hdrive-" + name, "--config", options_.config_path};
    argv.insert(argv.end(), options_.forwarded.begin(), options_.forwarded.end());
    if (access(argv[0].c_str(), X_OK) != 0) throw std::runtime_error("no executable " + argv[0]);
    spawn(c, argv);
    std::fprintf(stderr, "hdrive launch: started %s (pid %d)\n", name.c_str(), c.pid);
    children_.push_back(std::move(c));
  }
}

void Launcher::pump_output(int timeout_ms) {
  std::vector<pollfd> fds;
  for (const auto& c : children_) {
    if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return;
  }
  if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  for (auto& c : children_) {
    if (c.out_fd < 0) continue;
    char buf[4096];
    for (;;) {
      const ssize_t n = read(c.out_fd, buf, sizeof buf);
      if (n > 0) {
        c.pending.append(buf, static_cast<std::size_t>(n));
        std::size_t nl;
        while ((nl = c.pending.find('\n')) != std::string::npos) {
          std::fprintf(stdout, "[%s] %s\n", c.name.c_str(), c.pending.substr(0, nl).c_str());
          c.pending.erase(0, nl + 1);
        }
        continue;
      }
      if (n == 0) {  // writer closed: flush the partial line
        if (!c.pending.empty()) std::fprintf(stdout, "[%s] %s\n", c.name.c_str(), c.pending.c_str());
        c.pending.clear();
        close(c.out_fd);
        c.out_fd = -1;
      }
      break;
    }
  }
  std::fflush(stdout);
}

bool Launcher::reap() {
  bool any = false;
  for (auto& c : children_) {
    if (!c.running) continue;
    if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
      c.running = false;
      any = true;
    }
  }
  return any;
}

void Launcher::stop_all() {
  // The loop services first, then the logger, so it records their last words (the servo's
  // amplifiers-off command); RouDi after them all.
  auto running = [&](bool logger) {
    for (const auto& c : children_) {
      if (c.running && c.pid != roudi_ && (c.name == "logger") == logger) return true;
    }
    return false;
  };
  for (const bool logger : {false, true}) {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      if (it->running && it->pid != roudi_ && (it->name == "logger") == logger) kill(it->pid, SIGTERM);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.stop_timeout);
    while (running(logger) && std::chrono::steady_clock::now() < deadline) {
      pump_output(20);
      reap();
    }
    for (auto& c : children_) {
      if (c.running && c.pid != roudi_ && (c.name == "logger") == logger) {
        std::fprintf(stderr, "hdrive launch: %s did not stop within %.0f s: killing it\n", c.name.c_str(), options_.stop_timeout);
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &c.status, 0);
        c.running = false;
      }
    }
  }
  for (auto& c : children_) {
    if (c.running && c.pid == roudi_) {
      kill(c.pid, SIGTERM);
      waitpid(c.pid, &c.status, 0);
      c.running = false;
    }
  }
  pump_output(0);
}

bool Launcher::roudi_stuck_too_long(double now) {
  if (roudi_ < 0 || now - roudi_checked_at_ < 0.5) return false;
  roudi_checked_at_ = now;
  // A live RouDi drains its socket within ms; the services' keep-alives fill a stuck one's.
  if (!transport::roudi_stuck(deployment_.transport.roudi_socket, 0)) {
    roudi_stuck_since_ = -1.0;
    return false;
  }
  if (roudi_stuck_since_ < 0.0) roudi_stuck_since_ = now;
  return now - roudi_stuck_since_ >= kRoudiStuckSeconds;
}

void Launcher::restart_after_roudi(const std::string& what) {
  ++roudi_restarts_;
  roudi_stuck_since_ = -1.0;
  std::fprintf(stderr,
               "hdrive launch: RouDi %s: stopping every service (amplifiers off), then "
               "restarting RouDi and the graph (restart %d of %d); the logger writes %s\n",
               what.c_str(), roudi_restarts_, kMaxRoudiRestarts,
               restart_log_path(deployment_.log_path, roudi_restarts_).c_str());
  // The services' iceoryx ports lived in the dead RouDi's segments: a new RouDi cannot reconnect
  // them, so every service starts afresh (the supervisor idle: enable again to run).
  stop_all();
  children_.clear();
  roudi_ = -1;
  restart_note_ = "restarted by hdrive launch after RouDi " + what + "; the log before is " +
                  (roudi_restarts_ == 1 ? deployment_.log_path : restart_log_path(deployment_.log_path, roudi_restarts_ - 1));
  ensure_roudi();
  start_services();
  std::fprintf(stderr, "hdrive launch: graph restarted after RouDi's %s (restart %d)\n",
               what.rfind("stuck", 0) == 0 ? "wedge" : "death", roudi_restarts_);
}

int Launcher::supervise() {
  const bool lockstep = deployment_.timing == service::Timing::lockstep;
  int code = 0;
  while (!runtime::stop_requested()) {
    pump_output(100);
    if (!lockstep && roudi_restarts_ < kMaxRoudiRestarts && roudi_stuck_too_long(std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count())) {
      for (auto& c : children_) {
        if (c.running && c.pid == roudi_) {
          kill(c.pid, SIGKILL);  // a wedged RouDi never answers SIGTERM's clean-up
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      }
      char what[192];
      std::snprintf(what, sizeof what, "stuck: it has not read %s for %.0f s (the iceoryx 2.0 wedge); killed it",
                    deployment_.transport.roudi_socket.c_str(), kRoudiStuckSeconds);
      restart_after_roudi(what);
      continue;
    }
    if (!reap()) continue;
    Child* ended = nullptr;
    for (auto& c : children_) {
      if (!c.running && !c.outlived) ended = &c;
    }
    if (ended == nullptr) continue;
    if (service::is_tool_service(ended->name)) {
      // Outside the control path (it only watches, and sends what hdrive cmd sends): a crashed
      // browser server must not end an experiment. Said now and again when the graph stops.
      ended->outlived = true;
      std::fprintf(stderr,
                   "hdrive launch: %s stopped unexpectedly (%s); the graph carries on without it "
                   "(start it again by hand: hdrive %s --config %s)\n",
                   ended->name.c_str(), describe_status(ended->status).c_str(), ended->name.c_str(),
                   options_.config_path.c_str());
      continue;
    }
    if (ended->pid == roudi_ && !lockstep && roudi_restarts_ < kMaxRoudiRestarts) {
      restart_after_roudi("stopped unexpectedly (" + describe_status(ended->status) + ")");
      continue;
    }
    if (lockstep && ended->name == "sim" && WIFEXITED(ended->status) && WEXITSTATUS(ended->status) == 0) {
      // At once: servo and supervisor would time out on the samples that stopped (a fault row
      // the run did not have); the logger, stopped after them, still takes what is in flight.
      std::fprintf(stderr, "hdrive launch: lockstep run complete; stopping the graph\n");
    } else {
      std::fprintf(stderr, "hdrive launch: %s stopped unexpectedly (%s); stopping the graph\n",
                   ended->name.c_str(), describe_status(ended->status).c_str());
      code = 1;
    }
    break;
  }
  stop_all();
  for (const auto& c : children_) {
    const bool clean = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
    if (c.outlived) {  // not the graph's failure: the exit code stays the graph's
      std::fprintf(stderr, "hdrive launch: note: %s had stopped during the run (%s); the graph ran on without it\n",
                   c.name.c_str(), describe_status(c.status).c_str());
      continue;
    }
    if (!clean && service::is_tool_service(c.name)) {
      std::fprintf(stderr, "hdrive launch: note: %s ended with %s\n", c.name.c_str(), describe_status(c.status).c_str());
      continue;
    }
    if (!clean && c.pid != roudi_ && code == 0) {
      std::fprintf(stderr, "hdrive launch: %s ended with %s\n", c.name.c_str(), describe_status(c.status).c_str());
      code = 1;
    }
  }
  return code;
}

}  // namespace hdrive::tool
