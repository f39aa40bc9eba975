// Publishes a service's hdrive/status (heartbeat, lifecycle, loop statistics, fault) at a fixed
// rate and its hdrive/event samples, from a background thread, so the control loop never calls
// the middleware for supervision traffic. The loop hands over its statistics through a seqlock
// and its events through a lock-free single-producer queue: no locks, no allocation, no blocking.
//
// The same thread checks every endpoint of the process (EndpointRegistry, endpoints.h) once per
// period, so a mismatch between vendors or configurations is reported, not silently ignored:
//  - incompatible QoS: an endpoint's incompatible_qos counter grew (a remote reader or writer of
//    the topic was refused, e.g. a reliable reader of a best-effort topic, or, with XTypes type
//    information on both sides, a type of the same name with other fields): a warning event
//    (code kIncompatibleQos) per increase, and the status carries fault_code kIncompatibleQos and
//    the topic in `detail`, latched until the process ends (the remote endpoint stays refused);
//  - no match: a fast-path reader without any matched writer for longer than `no_match_grace`
//    (the loop's inputs; another vendor without UDP, another domain, partition or type name): a
//    warning event (code kNoMatch) and fault_code kNoMatch with the topic in `detail` until it
//    matches (then an info event).
// A fault the service set itself (set_fault with a code != 0) takes precedence in the status.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <unordered_map>

#include "hdrive/runtime/loop_stats.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/event_codes.h"

namespace hdrive::service {

/// Stable id of a service name (FNV-1a), the key of its status instance.
[[nodiscard]] std::uint32_t service_id(std::string_view name);

class StatusReporter {
 public:
  /// Status fault codes and event codes of the endpoint checks (services use 1..99).
  static constexpr std::uint32_t kIncompatibleQos = signals::code(signals::EventCode::incompatible_qos);
  static constexpr std::uint32_t kNoMatch = signals::code(signals::EventCode::no_writer_matched);

  /// Starts publishing every `period` seconds; a fast-path reader unmatched for `no_match_grace`
  /// seconds is reported.
  StatusReporter(transport::Participant& participant, std::string name, double period = 0.1,
                 double no_match_grace = 3.0);
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  // Loop side: lock-free, allocation-free.
  void set_lifecycle(signals::Lifecycle lifecycle) noexcept { lifecycle_.store(lifecycle); }
  /// `detail` must be a string literal (or otherwise outlive the reporter).
  void set_fault(std::uint32_t code, const char* detail) noexcept;
  void set_detail(const char* detail) noexcept { detail_.store(detail); }
  void publish_stats(const runtime::LoopStatsSnapshot& s) noexcept;
  /// Queues an event; `message` is copied (up to 127 bytes), so it may be a local buffer.
  /// Dropped (and counted) when full.
  void post_event(signals::Severity severity, std::uint32_t code, const char* message, double t) noexcept;

  /// Publishes once more (final lifecycle) and stops the thread.
  void stop();
  [[nodiscard]] std::uint64_t events_dropped() const noexcept { return events_dropped_.load(); }

 private:
  struct PendingEvent {
    signals::Severity severity;
    std::uint32_t code;
    double t;
    std::array<char, 128> message;  // copied: the loop may format the cause into a buffer of its own
  };
  struct EndpointWatch {
    double first_seen = 0.0;
    std::uint64_t incompatible_qos = 0;
    bool unmatched_reported = false;
  };
  void run();
  void publish_status();
  void drain_events();
  void check_endpoints();
  void emit_event(signals::Severity severity, std::uint32_t code, const std::string& message);

  std::string name_;
  std::uint32_t id_;
  double period_;
  Publisher<signals::ServiceStatus> status_;
  Publisher<signals::Event> events_;
  double start_;
  std::uint64_t heartbeat_ = 0;
  std::uint64_t event_seq_ = 0;
  // Status thread only.
  double no_match_grace_;
  std::unordered_map<const void*, EndpointWatch> watches_;
  std::string mismatch_detail_;
  std::uint32_t mismatch_code_ = 0;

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
