#include "hdrive/runtime/stop_signal.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace hdrive::runtime {

namespace {

std::atomic<bool> stop_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag must be signal-safe");

extern "C" void on_stop_signal(int /*signal*/) { request_stop(); }

}  // namespace

void request_stop() noexcept { stop_flag.store(true, std::memory_order_relaxed); }

bool stop_requested() noexcept { return stop_flag.load(std::memory_order_relaxed); }

void clear_stop_request() noexcept { stop_flag.store(false, std::memory_order_relaxed); }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (const int signal : {SIGINT, SIGTERM}) {
    if (sigaction(signal, &action, nullptr) != 0) {
      throw std::runtime_error("hdrive::log: sigaction(" + std::to_string(signal) +
                               ") failed: " + std::strerror(errno));
    }
  }
}

}  // namespace hdrive::runtime
