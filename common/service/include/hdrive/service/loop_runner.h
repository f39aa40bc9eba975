// The service loops' runner: what every service loop repeats (the stop check that is also the
// heartbeat, pacing, waiting for the input with its timeouts, loop statistics, fault edges) in
// one place; a service supplies its cycle (its node and its wiring) as a class with the hooks
// below. Three shapes, as the services need them (docs/control.md "The service loops"):
//  - run_paced:    the plant sources (hdrive-sim, hdrive-bridge): a cycle before the deadline,
//                  the deadline (a PeriodicTimer's grid in real time; none in lockstep, where the
//                  cycle's own waits pace it), the cycle after it.
//  - run_on_input: the servo and the supervisor: woken by a sample, with a timeout that is the
//                  missing-sample path once a sample was seen.
//  - run_polling:  hdrive-telemetry: polls like the logger (a reader asleep on its WaitSet would
//                  make every writer of the fast path pay a wake-up) and sleeps when idle.
// Templates on the cycle, the input, the status sink, the stop flag and the clock: no virtual
// calls, no std::function, no allocation; the runners add no lock, I/O, log line or exception to
// the loop (what the cycle's hooks do is the service's). Tests supply fakes for all of them.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <thread>

#include "hdrive/runtime/loop_stats.h"
#include "hdrive/runtime/periodic_timer.h"
#include "hdrive/service/service_main.h"
#include "hdrive/signals/messages.h"

namespace hdrive::service {

/// The runners' clock: seconds on CLOCK_MONOTONIC, and the idle sleep of run_polling.
struct MonotonicClock {
  [[nodiscard]] double now() const noexcept { return runtime::monotonic_now(); }
  void sleep(std::chrono::nanoseconds d) const { std::this_thread::sleep_for(d); }
};

/// A fault's report: the status fault (code, detail), its event and, when set, the lifecycle.
struct FaultReport {
  std::uint32_t code = 0;
  const char* detail = "";  ///< status detail: a string literal (StatusReporter keeps the pointer)
  signals::Severity severity = signals::Severity::error;
  const char* event = "";  ///< event message: copied
  std::optional<signals::Lifecycle> lifecycle{};
};

/// Fault edges, reported once each: raise() on the edge into the fault sets the status fault,
/// posts the event and changes the lifecycle, in that order; a raise while raised reports
/// nothing; clear() on the edge out. `Status` is StatusReporter or a test's fake.
template <typename Status>
class BasicFaultLatch {
 public:
  explicit BasicFaultLatch(Status& status) noexcept : status_(&status) {}
  /// True on the edge (reported), false when already raised.
  bool raise(const FaultReport& r, double t) noexcept {
    if (raised_) return false;
    raised_ = true;
    status_->set_fault(r.code, r.detail);
    status_->post_event(r.severity, r.code, r.event, t);
    if (r.lifecycle) status_->set_lifecycle(*r.lifecycle);
    return true;
  }
  /// True on the edge out (status fault 0 with `detail`, then the lifecycle when set).
  bool clear(const char* detail, std::optional<signals::Lifecycle> lifecycle = std::nullopt) noexcept {
    if (!raised_) return false;
    raised_ = false;
    status_->set_fault(0, detail);
    if (lifecycle) status_->set_lifecycle(*lifecycle);
    return true;
  }
  /// Takes `raised` as the state without a report: an edge another part reported (an operator
  /// reset that set the status itself, or a fault that one of higher precedence stands for).
  void assume(bool raised) noexcept { raised_ = raised; }
  [[nodiscard]] bool raised() const noexcept { return raised_; }

 private:
  Status* status_;
  bool raised_ = false;
};
using FaultLatch = BasicFaultLatch<StatusReporter>;

/// A cycle may be a class of its own or one of the aggregates below, built from lambdas before
/// the loop (each its own type: no std::function); a hook left out is NoHook, i.e. absent.
struct NoHook {};

// --- run_paced --------------------------------------------------------------------------------

enum class Pacing {
  grid,      ///< real time: the timer's deadline between before() and after()
  lockstep,  ///< as fast as the cycle's own waits allow (the sample's answer, the logger)
};

/// What before() found: run the cycle, or idle through this period (an unselected plant
/// source: statistics recorded, the deadline waited for, idle(), no statistics published).
enum class Step { run, idle };

/// Paced loop. `cycle` has:
///   Step before(double start)  the part before the deadline (start [s] on `clock`)
///   void after()               the part after it (in lockstep: right after before())
/// and optionally
///   void idle()                after the deadline of an idle period
///   bool more()                false ends the loop (checked first in every iteration)
///   void recorded(double end)  after each cycle's statistics, with the cycle's end [s]
/// Statistics: in real time a cycle ends at its deadline wait (the part after it is the
/// answer's time, not the loop's); in lockstep it ends after after().
template <typename Cycle, typename Timer, typename Status, typename Stop, typename Clock = MonotonicClock>
void run_paced(Stop&& stop, Status& status, Pacing pacing, Timer& timer, runtime::LoopStats& stats, Cycle& cycle,
               const Clock& clock = {}) {
  auto record = [&](double start) {
    const double end = clock.now();
    stats.record(start, end);
    if constexpr (requires { cycle.recorded(end); }) cycle.recorded(end);
  };
  while (!stop()) {
    if constexpr (requires { cycle.more(); }) {
      if (!cycle.more()) break;
    }
    const double start = clock.now();
    if (cycle.before(start) == Step::idle) {
      record(start);
      (void)timer.wait_next();
      if constexpr (requires { cycle.idle(); }) cycle.idle();
      continue;
    }
    if (pacing == Pacing::grid) {
      record(start);
      (void)timer.wait_next();
    }
    cycle.after();
    if (pacing == Pacing::lockstep) record(start);
    status.publish_stats(stats.snapshot());
  }
}

template <typename Before, typename After, typename Idle = NoHook, typename More = NoHook, typename Recorded = NoHook>
struct PacedCycle {
  Before before{};
  After after{};
  Idle idle{};
  More more{};
  Recorded recorded{};
};

// --- run_on_input -----------------------------------------------------------------------------

struct InputTiming {
  std::chrono::nanoseconds first_wait;      ///< the wait before a sample was seen (the stop check's period)
  std::chrono::nanoseconds sample_timeout;  ///< after it: longer without a sample is a missing one
};

/// What the cycle does after a missing sample.
enum class AfterMissing {
  keep_guarding,    ///< the timeout stays armed: missing() again after every further timeout
  wait_for_return,  ///< one missing() per outage: back to the first wait until a sample comes
};

/// Input-driven loop on `input` (wait(nanoseconds) -> bool: data arrived). `cycle` has:
///   void between(bool seen)        each iteration before the wait (seen: a sample was seen)
///   bool take(double start)        takes what is pending; true when it served a sample (of the
///                                  writer followed; refused ones do not count)
///   AfterMissing missing()         no sample within sample_timeout (only once one was seen)
/// and optionally
///   void after_cycle()             after a served cycle's statistics and after missing()
/// A wake-up that served nothing (refused samples alone, an impostor flooding the topic) does
/// not hide a missing sample: it is one once sample_timeout passed since the last served one.
/// A stop that ends a wait is not a missing sample.
template <typename Cycle, typename Input, typename Status, typename Stop, typename Clock = MonotonicClock>
void run_on_input(Stop&& stop, Status& status, Input& input, const InputTiming& timing, runtime::LoopStats& stats,
                  Cycle& cycle, const Clock& clock = {}) {
  const double timeout_s = std::chrono::duration<double>(timing.sample_timeout).count();
  bool seen = false;
  double last_good = 0.0;  // [s] when the last sample was served
  auto after_cycle = [&] {
    if constexpr (requires { cycle.after_cycle(); }) cycle.after_cycle();
  };
  while (!stop()) {
    cycle.between(seen);
    if (input.wait(seen ? timing.sample_timeout : timing.first_wait)) {
      const double start = clock.now();
      if (cycle.take(start)) {
        seen = true;
        last_good = start;
        stats.record(start, clock.now());
        status.publish_stats(stats.snapshot());
        after_cycle();
        continue;
      }
      if (!seen || start - last_good <= timeout_s) continue;
    }
    if (!seen) continue;  // nothing to guard before the first sample
    if (stop()) break;    // stopped while waiting: not a missing sample
    if (cycle.missing() == AfterMissing::wait_for_return) seen = false;
    after_cycle();
  }
}

template <typename Between, typename Take, typename Missing, typename AfterCycle = NoHook>
struct InputCycle {
  Between between{};
  Take take{};
  Missing missing{};
  AfterCycle after_cycle{};
};

// --- run_polling ------------------------------------------------------------------------------

struct PollTiming {
  std::chrono::nanoseconds idle_sleep;  ///< after a poll that took nothing
  double stats_every;                   ///< [s] statistics published at most this often
};

/// Polling loop. `cycle` has:
///   std::size_t poll(double start)        takes what is pending; returns how many samples
/// and optionally
///   void polled(std::size_t taken, double end)  after the poll, before its statistics
template <typename Cycle, typename Status, typename Stop, typename Clock = MonotonicClock>
void run_polling(Stop&& stop, Status& status, const PollTiming& timing, runtime::LoopStats& stats, Cycle& cycle,
                 const Clock& clock = {}) {
  double last_stats = clock.now();
  std::size_t taken = 1;
  while (!stop()) {
    if (taken == 0) clock.sleep(timing.idle_sleep);
    const double start = clock.now();
    taken = cycle.poll(start);
    const double end = clock.now();
    if constexpr (requires { cycle.polled(taken, end); }) cycle.polled(taken, end);
    stats.record(start, end);
    if (end - last_stats > timing.stats_every) {
      status.publish_stats(stats.snapshot());
      last_stats = end;
    }
  }
}

template <typename Poll, typename Polled = NoHook>
struct PollingCycle {
  Poll poll{};
  Polled polled{};
};

/// A service's stop flag for the runners (ServiceContext::stop_requested: also the heartbeat).
[[nodiscard]] inline auto stop_flag(const ServiceContext& ctx) {
  return [&ctx] { return ctx.stop_requested(); };
}

}  // namespace hdrive::service
