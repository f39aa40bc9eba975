#include "hdrive/service/status_reporter.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <unordered_set>
#include <vector>

#include "hdrive/runtime/periodic_timer.h"

namespace hdrive::service {

std::uint32_t service_id(std::string_view name) {
  std::uint32_t h = 2166136261u;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h;
}

StatusReporter::StatusReporter(transport::Participant& participant, std::string name, double period,
                               double no_match_grace)
    : name_(std::move(name)),
      id_(service_id(name_)),
      period_(period),
      status_(participant),
      events_(participant),
      start_(runtime::monotonic_now()),
      no_match_grace_(no_match_grace),
      thread_([this] { run(); }) {}

StatusReporter::~StatusReporter() { stop(); }

void StatusReporter::set_fault(std::uint32_t code, const char* detail) noexcept {
  fault_code_.store(code);
  detail_.store(detail);
}

void StatusReporter::publish_stats(const runtime::LoopStatsSnapshot& s) noexcept {
  const std::uint32_t seq = stats_seq_.load(std::memory_order_relaxed);
  stats_seq_.store(seq + 1, std::memory_order_release);  // odd: write in progress
  std::atomic_thread_fence(std::memory_order_release);
  stats_ = s;
  std::atomic_thread_fence(std::memory_order_release);
  stats_seq_.store(seq + 2, std::memory_order_release);
}

void StatusReporter::post_event(signals::Severity severity, std::uint32_t code, const char* message,
                                double t) noexcept {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= kEvents) {
    events_dropped_.fetch_add(1);
    return;
  }
  PendingEvent& e = ring_[head % kEvents];
  e.severity = severity;
  e.code = code;
  e.t = t;
  std::snprintf(e.message.data(), e.message.size(), "%s", message);
  head_.store(head + 1, std::memory_order_release);
}

void StatusReporter::drain_events() {
  std::size_t tail = tail_.load(std::memory_order_relaxed);
  while (tail != head_.load(std::memory_order_acquire)) {
    const PendingEvent e = ring_[tail % kEvents];
    tail_.store(++tail, std::memory_order_release);
    signals::Event ev;
    ev.seq = ++event_seq_;
    ev.t = e.t;
    ev.service_id = id_;
    ev.severity = e.severity;
    ev.code = e.code;
    ev.message.assign(std::string(name_) + ": " + e.message.data());
    events_.publish(ev);
  }
}

void StatusReporter::emit_event(signals::Severity severity, std::uint32_t code, const std::string& message) {
  signals::Event ev;
  ev.seq = ++event_seq_;
  ev.t = runtime::monotonic_now() - start_;
  ev.service_id = id_;
  ev.severity = severity;
  ev.code = code;
  ev.message.assign(name_ + ": " + message);
  events_.publish(ev);
  std::fprintf(stderr, "hdrive-%s: %s\n", name_.c_str(), message.c_str());
}

void StatusReporter::check_endpoints() {
  const double now = runtime::monotonic_now();
  std::unordered_set<const void*> live;
  std::string unmatched;  // topics of fast-path readers without a writer, this round
  struct Note {
    signals::Severity severity;
    std::uint32_t code;
    std::string message;
  };
  std::vector<Note> notes;  // emitted after the registry's lock is released
  EndpointRegistry::instance().for_each([&](const void* endpoint, const EndpointHealth& h) {
    live.insert(endpoint);
    auto [it, added] = watches_.try_emplace(endpoint);
    EndpointWatch& w = it->second;
    if (added) w.first_seen = now;
    const char* role = h.is_writer ? "writer" : "reader";
    if (h.incompatible_qos > w.incompatible_qos) {
      const std::string what = "incompatible QoS on " + std::string(h.topic) + " (" + role + "): " +
                               std::to_string(h.incompatible_qos) + " remote " + (h.is_writer ? "reader(s)" : "writer(s)") +
                               " refused";
      notes.push_back({signals::Severity::warning, kIncompatibleQos, what + "; check the remote's QoS and type against docs/topics.md"});
      mismatch_code_ = kIncompatibleQos;
      mismatch_detail_ = what;
      w.incompatible_qos = h.incompatible_qos;
    }
    if (h.is_writer || h.profile != transport::QosProfile::fast_path) return;
    if (h.matched > 0) {
      if (w.unmatched_reported) notes.push_back({signals::Severity::info, kNoMatch, "matched a writer on " + std::string(h.topic)});
      w.unmatched_reported = false;
    } else if (now - w.first_seen >= no_match_grace_) {
      if (!w.unmatched_reported) {
        notes.push_back({signals::Severity::warning, kNoMatch,
                         "no writer matched on " + std::string(h.topic) + " (reader) after " +
                             std::to_string(no_match_grace_) + " s: other domain, partition, vendor path or type?"});
      }
      w.unmatched_reported = true;
      unmatched += (unmatched.empty() ? "" : ", ") + std::string(h.topic);
    }
  });
  std::erase_if(watches_, [&](const auto& kv) { return !live.count(kv.first); });
  for (const Note& n : notes) emit_event(n.severity, n.code, n.message);
  if (mismatch_code_ != kIncompatibleQos) {  // incompatible QoS stays latched
    mismatch_code_ = unmatched.empty() ? 0 : kNoMatch;
    mismatch_detail_ = unmatched.empty() ? "" : "no writer matched on " + unmatched;
  }
}

void StatusReporter::publish_status() {
  runtime::LoopStatsSnapshot s;
  for (int tries = 0; tries < 100; ++tries) {
    const std::uint32_t before = stats_seq_.load(std::memory_order_acquire);
    if (before & 1u) continue;
    std::atomic_thread_fence(std::memory_order_acquire);
    s = stats_;
    std::atomic_thread_fence(std::memory_order_acquire);
    if (stats_seq_.load(std::memory_order_acquire) == before) break;
  }
  signals::ServiceStatus st;
  st.service_id = id_;
  st.name.assign(name_);
  char host[64] = {};
  gethostname(host, sizeof host - 1);
  st.host.assign(host);
  st.lifecycle = lifecycle_.load();
  st.heartbeat = ++heartbeat_;
  st.uptime = runtime::monotonic_now() - start_;
  st.cycles = s.cycles;
  st.overruns = s.overruns;
  st.period_mean = s.period_mean;
  st.period_max = s.period_max;
  st.exec_mean = s.exec_mean;
  st.exec_max = s.exec_max;
  st.fault_code = fault_code_.load();
  st.detail.assign(detail_.load());
  if (st.fault_code == 0 && mismatch_code_ != 0) {  // the service's own fault first
    st.fault_code = mismatch_code_;
    st.detail.assign(mismatch_detail_);
  }
  status_.publish(st);
}

void StatusReporter::run() {
  runtime::PeriodicTimer timer(period_);
  while (running_.load()) {
    drain_events();
    check_endpoints();
    publish_status();
    timer.wait_next();
  }
}

void StatusReporter::stop() {
  if (!thread_.joinable()) return;
  running_.store(false);
  thread_.join();
  drain_events();
  publish_status();
}

}  // namespace hdrive::service
