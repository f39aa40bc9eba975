#include "hdrive/service/sd_notify.h"

#include <systemd/sd-daemon.h>

#include <cstdlib>

namespace hdrive::service {

bool sd_notify_message(const std::string& message) {
  // unset_environment = 0: child processes (none today) would see the same socket.
  return sd_notify(0, message.c_str()) > 0;
}

std::chrono::microseconds sd_watchdog_interval() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return std::chrono::microseconds(0);
  return std::chrono::microseconds(static_cast<std::int64_t>(usec));
}

LoopHeartbeat::LoopHeartbeat() {
  if (std::getenv("NOTIFY_SOCKET") == nullptr) return;
  // systemd's advice: ping at half the interval. Readiness alone (no WatchdogSec=) still needs
  // the thread to see the first beat; it then checks at 10 Hz and sends nothing else.
  const auto interval = sd_watchdog_interval();
  const auto ping_every = interval.count() > 0 ? interval / 2 : std::chrono::microseconds(0);
  thread_ = std::thread([this, ping_every] { run(ping_every); });
}

LoopHeartbeat::~LoopHeartbeat() { stop(); }

void LoopHeartbeat::stop() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  (void)sd_notify_message("STOPPING=1");
}

void LoopHeartbeat::run(std::chrono::microseconds ping_every) {
  const auto poll = ping_every.count() > 0 ? std::min<std::chrono::microseconds>(ping_every, std::chrono::milliseconds(100))
                                           : std::chrono::microseconds(std::chrono::milliseconds(100));
  bool ready = false;
  std::uint64_t seen = 0;
  auto next_ping = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, poll, [this] { return stopping_; });
    if (stopping_) break;
    const std::uint64_t now_beats = beats_.load(std::memory_order_relaxed);
    if (!ready && now_beats > 0) {
      ready = sd_notify_message("READY=1");
      seen = now_beats;
      next_ping = std::chrono::steady_clock::now() + ping_every;
      continue;
    }
    if (!ready || ping_every.count() == 0 || std::chrono::steady_clock::now() < next_ping) continue;
    // Ping only when the loop went round since the previous ping.
    if (now_beats != seen) {
      (void)sd_notify_message("WATCHDOG=1");
      seen = now_beats;
      next_ping = std::chrono::steady_clock::now() + ping_every;
    }
  }
}

}  // namespace hdrive::service
