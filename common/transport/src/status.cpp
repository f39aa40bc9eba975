// Status snapshots and the listener callbacks that feed the counters.

#include "hdrive/transport/status.h"

#include <thread>

namespace hdrive::transport::detail {

ReaderStatus ReaderCounters::snapshot() const noexcept {
  ReaderStatus s;
  s.matched_writers = matched.load(std::memory_order_relaxed);
  s.alive_writers = alive.load(std::memory_order_relaxed);
  s.not_alive_writers = not_alive.load(std::memory_order_relaxed);
  s.liveliness_lost = liveliness_lost.load(std::memory_order_relaxed);
  s.deadline_missed = deadline_missed.load(std::memory_order_relaxed);
  s.incompatible_qos = incompatible_qos.load(std::memory_order_relaxed);
  s.samples_lost = samples_lost.load(std::memory_order_relaxed);
  s.iox_samples = iox_samples.load(std::memory_order_relaxed);
  s.dds_samples = dds_samples.load(std::memory_order_relaxed);
  s.dds_local_dropped = dds_local_dropped.load(std::memory_order_relaxed);
  return s;
}

WriterStatus WriterCounters::snapshot() const noexcept {
  WriterStatus s;
  s.matched_readers = matched.load(std::memory_order_relaxed);
  s.deadline_missed = deadline_missed.load(std::memory_order_relaxed);
  s.incompatible_qos = incompatible_qos.load(std::memory_order_relaxed);
  s.liveliness_lost = liveliness_lost.load(std::memory_order_relaxed);
  s.network_readers = network_readers.load(std::memory_order_relaxed);
  s.iox_samples = iox_samples.load(std::memory_order_relaxed);
  s.dds_samples = dds_samples.load(std::memory_order_relaxed);
  return s;
}

bool wait_for_count(const std::atomic<std::int32_t>& count, std::int32_t target, std::chrono::nanoseconds timeout) noexcept {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (count.load(std::memory_order_relaxed) < target) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace hdrive::transport::detail
