// Publishes a service's hdrive/status (heartbeat, lifecycle, loop statistics, fault) at a fixed
// rate and its hdrive/event samples, from a background thread, so the control loop never calls
// the middleware for supervision traffic. The loop hands over its statistics through a seqlock
// and its events through a lock-free single-producer queue: no locks, no allocation, no blocking.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "hdrive/runtime/loop_stats.h"
#include "hdrive/service/endpoints.h"

namespace hdrive::service {

/// Stable id of a service name (FNV-1a), the key of its status instance.
[[nodiscard]] std::uint32_t service_id(std::string_view name);

class StatusReporter {
 public:
  /// Starts publishing every `period` seconds.
  StatusReporter(transport::Participant& participant, std::string name, double period = 0.1);
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  // Loop side: lock-free, allocation-free.
  void set_lifecycle(signals::Lifecycle lifecycle) noexcept { lifecycle_.store(lifecycle); }
  /// `detail` must be a string literal (or otherwise outlive the reporter).
  void set_fault(std::uint32_t code, const char* detail) noexcept;
  void set_detail(const char* detail) noexcept { detail_.store(detail); }
  void publish_stats(const runtime::LoopStatsSnapshot& s) noexcept;
  /// Queues an event; `message` must be a string literal. Dropped (and counted) when full.
  void post_event(signals::Severity severity, std::uint32_t code, const char* message, double t) noexcept;

  /// Publishes once more (final lifecycle) and stops the thread.
  void stop();
  [[nodiscard]] std::uint64_t events_dropped() const noexcept { return events_dropped_.load(); }

 private:
  struct PendingEvent {
    signals::Severity severity;
    std::uint32_t code;
    const char* message;
    double t;
  };
  void run();
  void publish_status();
  void drain_events();

  std::string name_;
  std::uint32_t id_;
  double period_;
  Publisher<signals::ServiceStatus> status_;
  Publisher<signals::Event> events_;
  double start_;
  std::uint64_t heartbeat_ = 0;
  std::uint64_t event_seq_ = 0;

  std::atomic<signals::Lifecycle> lifecycle_{signals::Lifecycle::inactive};
  std::atomic<std::uint32_t> fault_code_{0};
  std::atomic<const char*> detail_{""};

  std::atomic<std::uint32_t> stats_seq_{0};
  runtime::LoopStatsSnapshot stats_{};

  static constexpr std::size_t kEvents = 64;
  std::array<PendingEvent, kEvents> ring_{};
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> events_dropped_{0};

  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace hdrive::service
