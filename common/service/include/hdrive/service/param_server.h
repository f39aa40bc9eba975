// The service side of the parameter protocol (issue 13, docs/parameters.md): a thread of its own
// reads hdrive/parameter_request for this service and answers on hdrive/parameter_answer.
//   list, get: the values in force (the loop's, published to this thread lock-free);
//   set: validated and prepared here, off the loop (may allocate and throw), posted through a
//        tuning::Mailbox; the loop takes it at a cycle boundary (at_boundary: no allocation, lock
//        or throw), before the sample it names (at_sample) or the next one; then every parameter
//        of the request is answered with the value in force (or the refusal), and each change
//        goes to hdrive/parameter_change (the log's parameter_change table).
// The set is applied only if the values in force are still the ones it was validated against
// (a scheduled change in between: refused as busy), so a set is never applied half or on top of
// values it did not see. The thread never waits for the loop: while a set is pending it goes on
// answering list and get (and refuses other sets as busy), and a set for a sample further ahead
// than `max_ahead` samples of the last one served is refused at once (too_far_ahead), so no
// request, however numbered, can leave the service's parameters unanswerable for long.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "hdrive/nodes/tuning_schedule.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/valid_enums.h"
#include "hdrive/tuning/mailbox.h"
#include "hdrive/tuning/params.h"

namespace hdrive::service {

/// The parameter names of a request ("k0,k1"), split at commas; empty for none.
[[nodiscard]] std::vector<std::string> request_names(const signals::ParameterRequest& r);
/// The i-th value of a request (value0..value7).
[[nodiscard]] double request_value(const signals::ParameterRequest& r, std::size_t i);
inline constexpr std::size_t kMaxRequestValues = 8;
/// How far ahead a set may be scheduled: an hour of samples at `rate_hz` (the longest runs, soaks,
/// are an hour; a larger at_sample is a mistake or an attack, refused as too_far_ahead).
[[nodiscard]] constexpr std::uint64_t schedule_horizon(double rate_hz) noexcept {
  return static_cast<std::uint64_t>(3600.0 * rate_hz);
}

/// Values written by one thread (the loop) and read by another without locks (a seqlock over
/// atomics: the reader retries while a write is under way).
class SharedValues {
 public:
  explicit SharedValues(const tuning::ParamValues& v) noexcept { store(v); }
  void store(const tuning::ParamValues& v) noexcept {
    const std::uint32_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < v.v.size(); ++i) values_[i].store(v[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }
  [[nodiscard]] tuning::ParamValues load() const noexcept {
    tuning::ParamValues v;
    for (;;) {
      const std::uint32_t before = seq_.load(std::memory_order_acquire);
      for (std::size_t i = 0; i < v.v.size(); ++i) v[i] = values_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if ((before & 1u) == 0 && seq_.load(std::memory_order_relaxed) == before) return v;
    }
  }

 private:
  std::atomic<std::uint32_t> seq_{0};
  std::array<std::atomic<double>, tuning::kMaxParams> values_{};
};

template <class Tuning>
class ParamServer {
 public:
  /// prepare(in_force, request, running, out): validation and preparation (off the loop).
  using Prepare = std::function<tuning::Verdict(const tuning::ParamValues&, std::span<const tuning::NamedValue>,
                                                bool running, Tuning& out)>;

  /// `max_ahead`: the furthest a set's at_sample may lie beyond the last sample served
  /// (schedule_horizon(rate)).
  ParamServer(transport::Participant& p, const tuning::ServiceTable& table, const tuning::ParamValues& initial,
              Prepare prepare, std::uint64_t max_ahead)
      : requests_(p), answers_(p), changes_(p), table_(table), in_force_(initial), prepare_(std::move(prepare)),
        max_ahead_(max_ahead) {
    thread_ = std::thread([this] { run(); });
  }
  ~ParamServer() {
    stop_.store(true);
    thread_.join();
    publish_scheduled();  // a change of the last samples still reaches the log
  }
  ParamServer(const ParamServer&) = delete;
  ParamServer& operator=(const ParamServer&) = delete;

  /// Loop thread, at the cycle boundary before sample `seq` (time t): takes a posted set that is
  /// due (at_sample 0 or seq). `apply(const Tuning&, seq, t)` returns the tuning::Applied;
  /// `current` is the node's values in force. `immediate_only`: between samples without one at
  /// hand (an idle loop), only sets for the next boundary.
  template <class Apply>
  void at_boundary(std::uint64_t seq, double t, const tuning::ParamValues& current, Apply&& apply,
                   bool immediate_only = false) noexcept {
    if (seq > last_seq_.load(std::memory_order_relaxed)) last_seq_.store(seq, std::memory_order_relaxed);
    const Posted* p = box_.pending();
    if (p == nullptr) return;
    if (p->at_sample != 0 && (immediate_only || seq < p->at_sample)) return;
    tuning::Applied a;
    a.sample = seq;
    a.t = t;
    a.before = a.after = current;
    if (p->at_sample != 0 && seq > p->at_sample) {
      a.rule = tuning::Rule::too_late;
    } else if (!(current == p->base)) {
      a.rule = tuning::Rule::busy;
    } else {
      a = apply(p->tuning, seq, t);
      in_force_.store(a.after);
    }
    box_.answer(a);
  }
  /// Loop thread: a change applied outside a request (a scheduled one, graph.set_at). Its values
  /// are the ones in force from now on; its hdrive/parameter_change messages (who: `schedule`)
  /// are published from the server's thread, not the loop's. No allocation, lock or throw.
  void scheduled(const tuning::Applied& a) noexcept {
    in_force_.store(a.after);
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);  // 16 boundaries' changes unpublished: never in practice
      return;
    }
    ring_[head % ring_.size()] = a;
    head_.store(head + 1, std::memory_order_release);
  }
  /// Scheduled changes whose messages were lost to a full ring.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Loop thread: whether the service runs (idle-only parameters refused).
  void set_running(bool running) noexcept { running_.store(running, std::memory_order_relaxed); }

 private:
  struct Posted {
    Tuning tuning{};
    tuning::ParamValues base{};
    std::uint64_t at_sample = 0;
  };
  /// The set whose Posted waits in the mailbox for the loop.
  struct Waiting {
    signals::ParameterRequest request;
    std::vector<std::string> names;
  };

  signals::ParameterAnswer answer_for(const signals::ParameterRequest& r, std::size_t index, std::uint32_t count,
                                      const tuning::ParamValues& v) const {
    signals::ParameterAnswer a;
    a.request_id = r.request_id;
    a.client_id = r.client_id;
    a.service.assign(table_.service);
    a.accepted = true;
    a.in_force = true;
    a.rule.assign(tuning::rule_name(tuning::Rule::ok));
    a.count = count;
    const tuning::ParamDecl& d = table_.params[index];
    a.name.assign(d.name);
    a.value = v[index];
    a.unit.assign(d.unit);
    a.min = d.min;
    a.max = d.max;
    a.default_value = d.default_value;
    a.live = d.when == tuning::When::live;
    a.detail.assign(d.meaning);
    return a;
  }

  void refuse(const signals::ParameterRequest& r, const tuning::Verdict& v) {
    signals::ParameterAnswer a;
    a.request_id = r.request_id;
    a.client_id = r.client_id;
    a.service.assign(table_.service);
    a.accepted = false;
    a.in_force = true;  // `value`: the one still in force
    a.rule.assign(tuning::rule_name(v.rule));
    a.count = 1;
    a.name.assign(v.name);
    if (const auto i = table_.find(v.name)) a.value = in_force_.load()[*i];
    a.detail.assign(v.detail);
    answers_.publish(a);
  }

  /// The parameters a get names (all for none); a refusal for an unknown one.
  bool named(const signals::ParameterRequest& r, std::vector<std::size_t>& out) {
    const std::vector<std::string> names = request_names(r);
    if (names.empty() || r.op == signals::ParameterOp::list) {
      for (std::size_t i = 0; i < table_.params.size(); ++i) out.push_back(i);
      return true;
    }
    for (const std::string& n : names) {
      const auto i = table_.find(n);
      if (!i) {
        refuse(r, tuning::Verdict{tuning::Rule::unknown_name, n, std::string(table_.service) + " has no such parameter"});
        return false;
      }
      out.push_back(*i);
    }
    return true;
  }

  void handle_set(const signals::ParameterRequest& r) {
    const std::vector<std::string> names = request_names(r);
    if (names.empty() || names.size() > kMaxRequestValues) {
      refuse(r, tuning::Verdict{tuning::Rule::unknown_name, "", "a set names 1 to 8 parameters"});
      return;
    }
    std::vector<tuning::NamedValue> items;
    for (std::size_t i = 0; i < names.size(); ++i) items.push_back({names[i], request_value(r, i)});
    const std::uint64_t last = last_seq_.load(std::memory_order_relaxed);
    if (r.at_sample > last && r.at_sample - last > max_ahead_) {
      refuse(r, tuning::Verdict{tuning::Rule::too_far_ahead, names.front(),
                                "sample " + std::to_string(r.at_sample) + " is more than " + std::to_string(max_ahead_) +
                                    " samples after the last one served (" + std::to_string(last) + ")"});
      return;
    }
    Posted posted;
    posted.base = in_force_.load();
    posted.at_sample = r.at_sample;
    tuning::Verdict v;
    try {
      v = prepare_(posted.base, items, running_.load(std::memory_order_relaxed), posted.tuning);
    } catch (const std::exception& e) {
      v = tuning::Verdict{tuning::Rule::no_servo_design, "", e.what()};
    }
    if (!v.ok()) {
      refuse(r, v);
      return;
    }
    if (!box_.post(posted)) {  // the slot holds the waiting set until the loop has answered it
      const signals::ParameterRequest& w = waiting_->request;
      refuse(r, tuning::Verdict{tuning::Rule::busy, "",
                                "request " + std::to_string(w.request_id) + " of '" + std::string(w.client.view()) +
                                    "' is pending" +
                                    (w.at_sample != 0 ? " (for sample " + std::to_string(w.at_sample) + ")"
                                                      : std::string())});
      return;
    }
    const auto count = static_cast<std::uint32_t>(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {  // validated: the first answer
      signals::ParameterAnswer ans = answer_for(r, *table_.find(names[i]), count, posted.tuning.values);
      ans.index = static_cast<std::uint32_t>(i);
      ans.in_force = false;
      ans.sample = r.at_sample;
      ans.detail.assign("validated; applied at the next cycle boundary (or before sample at_sample)");
      answers_.publish(ans);
    }
    waiting_ = Waiting{r, names};
  }

  /// The loop's answer to the waiting set, once it gave one: the values in force (or the
  /// refusal) for the client, the change messages for the log.
  void finish_waiting() {
    if (!waiting_) return;
    const std::optional<tuning::Applied> a = box_.take_answer();
    if (!a) return;
    const Waiting w = std::move(*waiting_);
    waiting_.reset();
    const signals::ParameterRequest& r = w.request;
    const std::vector<std::string>& names = w.names;
    if (a->rule != tuning::Rule::ok) {
      refuse(r, tuning::Verdict{a->rule, names.front(),  // the answer carries its value, still in force
                                a->rule == tuning::Rule::too_late
                                    ? "sample " + std::to_string(r.at_sample) + " was served already (now " +
                                          std::to_string(a->sample) + ")"
                                : a->rule == tuning::Rule::busy ? "the values changed meanwhile (a scheduled change); ask again"
                                : a->rule == tuning::Rule::out_of_bounds
                                    ? "the controller plugin refused it at the cycle boundary; nothing changed"
                                    : "an idle-only parameter while the service runs"});
      return;
    }
    const auto count = static_cast<std::uint32_t>(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
      signals::ParameterAnswer ans = answer_for(r, *table_.find(names[i]), count, a->after);
      ans.index = static_cast<std::uint32_t>(i);
      ans.sample = a->sample;
      answers_.publish(ans);
    }
    std::array<signals::ParameterChange, tuning::kMaxParams> rows;
    const std::size_t n = nodes::change_messages(table_, *a, r.client.view(), rows);
    for (std::size_t i = 0; i < n; ++i) changes_.publish(rows[i]);
  }

  void handle(const signals::ParameterRequest& r) {
    if (!signals::valid_enums(r)) {  // a foreign writer's op value no IDL enumerator names: not served as a get
      refuse(r, tuning::Verdict{tuning::Rule::wrong_type, "",
                                "unknown parameter operation " + std::to_string(static_cast<int>(r.op)) +
                                    " (list, get or set)"});
      return;
    }
    if (r.op == signals::ParameterOp::set) {
      handle_set(r);
      return;
    }
    std::vector<std::size_t> which;
    if (!named(r, which)) return;
    const tuning::ParamValues v = in_force_.load();
    for (std::size_t i = 0; i < which.size(); ++i) {
      signals::ParameterAnswer a = answer_for(r, which[i], static_cast<std::uint32_t>(which.size()), v);
      a.index = static_cast<std::uint32_t>(i);
      answers_.publish(a);
    }
  }

  void publish_scheduled() {
    for (std::size_t tail = tail_.load(std::memory_order_relaxed); tail != head_.load(std::memory_order_acquire);
         tail_.store(++tail, std::memory_order_release)) {
      std::array<signals::ParameterChange, tuning::kMaxParams> rows;
      const std::size_t n = nodes::change_messages(table_, ring_[tail % ring_.size()], nodes::kScheduleWho, rows);
      for (std::size_t i = 0; i < n; ++i) changes_.publish(rows[i]);
    }
  }

  void run() {
    std::vector<signals::ParameterRequest> batch;
    while (!stop_.load()) {
      publish_scheduled();
      finish_waiting();
      // While a set waits for the loop, poll its answer every 200 us (a boundary is a sample away).
      if (!requests_.wait(waiting_ ? std::chrono::microseconds(200) : std::chrono::microseconds(10000))) continue;
      batch.clear();
      requests_.take_each([&](const signals::ParameterRequest& r) {
        if (r.service.view() == table_.service) batch.push_back(r);
      });
      for (const signals::ParameterRequest& r : batch) handle(r);
    }
  }

  Subscriber<signals::ParameterRequest> requests_;
  Publisher<signals::ParameterAnswer> answers_;
  Publisher<signals::ParameterChange> changes_;
  const tuning::ServiceTable& table_;
  SharedValues in_force_;
  Prepare prepare_;
  const std::uint64_t max_ahead_;
  std::atomic<std::uint64_t> last_seq_{0};  // the last sample the loop reached a boundary of
  std::optional<Waiting> waiting_;          // the server thread's own
  tuning::Mailbox<Posted, tuning::Applied> box_;
  std::atomic<bool> running_{false};
  // Scheduled changes from the loop (single producer, single consumer).
  std::array<tuning::Applied, 16> ring_{};
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hdrive::service
