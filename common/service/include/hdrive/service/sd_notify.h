// systemd readiness and watchdog (sd_notify(3), docs/deployment.md "systemd"). A service's loop
// calls LoopHeartbeat::beat() once per iteration (ServiceContext::stop_requested() does it); a
// background thread sends READY=1 after the first beat and WATCHDOG=1 every half watchdog
// interval, but only when beats arrived since its previous ping. A hung loop (or a stopped
// process) therefore stops the pings and systemd's WatchdogSec= restarts the service.
// Without NOTIFY_SOCKET (not started by systemd) nothing is sent and no thread runs.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace hdrive::service {

/// Sends one notification ("READY=1", "WATCHDOG=1", "STATUS=...", "STOPPING=1") to the socket in
/// NOTIFY_SOCKET. Returns false when there is no socket or sending failed.
bool sd_notify_message(const std::string& message);

/// The watchdog interval systemd asked for (WATCHDOG_USEC, honouring WATCHDOG_PID), or zero.
[[nodiscard]] std::chrono::microseconds sd_watchdog_interval();

class LoopHeartbeat {
 public:
  /// Starts the notifier thread when NOTIFY_SOCKET is set.
  LoopHeartbeat();
  ~LoopHeartbeat();
  LoopHeartbeat(const LoopHeartbeat&) = delete;
  LoopHeartbeat& operator=(const LoopHeartbeat&) = delete;

  /// Loop side: one relaxed atomic increment; no lock, no allocation, no system call.
  void beat() noexcept { beats_.fetch_add(1, std::memory_order_relaxed); }
  /// Sends STOPPING=1 and ends the thread (also done by the destructor).
  void stop();
  [[nodiscard]] bool active() const noexcept { return thread_.joinable(); }

 private:
  void run(std::chrono::microseconds ping_every);

  std::atomic<std::uint64_t> beats_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace hdrive::service
