// MatchMonitor: recounts the network readers of Cyclone fast-path writers off the loop (match_monitor.h).

#include "match_monitor.h"

#include <algorithm>
#include <chrono>

#include "cyclone_detail.h"

namespace hdrive::transport::detail {

MatchMonitor::MatchMonitor() : thread_([this] { run(); }) {}

MatchMonitor::~MatchMonitor() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void MatchMonitor::add(CycloneWriter* writer) {
  {
    const std::lock_guard lock(mutex_);
    writers_.push_back(writer);
  }
  poke();
}

void MatchMonitor::remove(CycloneWriter* writer) {
  const std::lock_guard lock(mutex_);  // waits for a recount in progress
  std::erase(writers_, writer);
}

void MatchMonitor::poke() noexcept {
  dirty_.store(true, std::memory_order_release);
  cv_.notify_one();
}

void MatchMonitor::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return stop_ || dirty_.load(std::memory_order_acquire); });
    if (stop_) break;
    dirty_.store(false, std::memory_order_release);
    for (CycloneWriter* w : writers_) w->recount_network_readers();
  }
}

}  // namespace hdrive::transport::detail
