// The service loops' runner (service/loop_runner.h) on fakes: the order of a paced cycle's parts,
// the deadline and the statistics; the input loop's timeout and missing-sample paths; the
// polling loop's idle sleep; fault edges reported once each. No middleware, no real clock.
#include "hdrive/service/loop_runner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace hdrive::service {
namespace {

using namespace std::chrono_literals;
using Log = std::vector<std::string>;

/// The status sink: every call, in order.
struct FakeStatus {
  Log* log;
  std::vector<std::uint32_t> fault_codes{}, event_codes{};
  std::vector<signals::Lifecycle> lifecycles{};
  void set_fault(std::uint32_t code, const char*) {
    log->push_back("fault " + std::to_string(code));
    fault_codes.push_back(code);
  }
  void post_event(signals::Severity, std::uint32_t code, const char*, double) {
    log->push_back("event " + std::to_string(code));
    event_codes.push_back(code);
  }
  void set_lifecycle(signals::Lifecycle l) {
    log->push_back("lifecycle");
    lifecycles.push_back(l);
  }
  void publish_stats(const runtime::LoopStatsSnapshot& s) { log->push_back("stats " + std::to_string(s.cycles)); }
};

/// Time advances by `step` at every reading; sleeps are logged and advance it too.
struct FakeClock {
  Log* log;
  mutable double t = 0.0;
  double step = 0.001;
  double now() const { return t += step; }
  void sleep(std::chrono::nanoseconds d) const {
    log->push_back("sleep");
    t += std::chrono::duration<double>(d).count();
  }
};

struct FakeTimer {
  Log* log;
  bool wait_next() {
    log->push_back("deadline");
    return true;
  }
};

/// Stops after `n` checks.
struct StopAfter {
  int n;
  bool operator()() { return n-- <= 0; }
};

/// One test's fakes, all logging to `log`.
struct Fakes {
  Log log;
  FakeStatus status{&log};
  FakeTimer timer{&log};
  FakeClock clock{&log};
  runtime::LoopStats stats{0.001};
};

struct PacedCycle {
  Log* log;
  std::vector<Step> steps;  // before()'s answers, one per cycle
  std::size_t i = 0;
  std::size_t limit = 1000;  // more() false from this cycle on
  Step before(double) {
    log->push_back("before");
    return steps[i++ % steps.size()];
  }
  void after() { log->push_back("after"); }
  void idle() { log->push_back("idle"); }
  bool more() const { return i < limit; }
};

TEST(LoopRunner, GridCycleRecordsThenWaitsForTheDeadlineThenAnswers) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  PacedCycle cycle{&log, {Step::run}};
  run_paced(StopAfter{2}, status, Pacing::grid, timer, stats, cycle, clock);
  // The statistics of cycle k are recorded before its deadline (published after its answer).
  EXPECT_EQ(log, (Log{"before", "deadline", "after", "stats 1", "before", "deadline", "after", "stats 2"}));
}

TEST(LoopRunner, LockstepCycleHasNoDeadlineAndEndsAfterTheAnswer) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  PacedCycle cycle{&log, {Step::run}};
  run_paced(StopAfter{2}, status, Pacing::lockstep, timer, stats, cycle, clock);
  EXPECT_EQ(log, (Log{"before", "after", "stats 1", "before", "after", "stats 2"}));
}

TEST(LoopRunner, IdlePeriodWaitsForTheDeadlineAndPublishesNoStatistics) {
  for (const Pacing pacing : {Pacing::grid, Pacing::lockstep}) {
    Fakes f;
    auto& [log, status, timer, clock, stats] = f;
    PacedCycle cycle{&log, {Step::idle, Step::run}};
    run_paced(StopAfter{2}, status, pacing, timer, stats, cycle, clock);
    // The idle cycle's statistics are recorded (the run cycle's snapshot counts 2), not published.
    const Log run = pacing == Pacing::grid ? Log{"before", "deadline", "after", "stats 2"} : Log{"before", "after", "stats 2"};
    Log expected{"before", "deadline", "idle"};
    expected.insert(expected.end(), run.begin(), run.end());
    EXPECT_EQ(log, expected);
  }
}

TEST(LoopRunner, MoreFalseEndsThePacedLoopBeforeTheNextCycle) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  PacedCycle cycle{&log, {Step::run}};
  cycle.limit = 3;
  run_paced(StopAfter{1000}, status, Pacing::lockstep, timer, stats, cycle, clock);
  EXPECT_EQ(cycle.i, 3u);
  EXPECT_EQ(stats.snapshot().cycles, 3u);
}

TEST(LoopRunner, StopEndsThePacedLoop) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  PacedCycle cycle{&log, {Step::run}};
  run_paced(StopAfter{0}, status, Pacing::grid, timer, stats, cycle, clock);
  EXPECT_TRUE(log.empty());
  run_paced(StopAfter{5}, status, Pacing::grid, timer, stats, cycle, clock);
  EXPECT_EQ(cycle.i, 5u);
}

/// The input: wait() answers from a script (true: data arrived), logging the timeout asked for.
struct FakeInput {
  Log* log;
  std::vector<bool> arrivals;
  std::size_t i = 0;
  bool wait(std::chrono::nanoseconds timeout) {
    log->push_back("wait " + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()));
    return arrivals[i++];
  }
};

struct InputCycle {
  Log* log;
  std::vector<bool> served;  // take()'s answers, one per wake-up
  AfterMissing after_missing = AfterMissing::keep_guarding;
  std::size_t takes = 0;
  std::vector<bool> seen_at_between{};
  void between(bool seen) { seen_at_between.push_back(seen); }
  bool take(double) {
    log->push_back("take");
    return served[takes++];
  }
  AfterMissing missing() {
    log->push_back("missing");
    return after_missing;
  }
  void after_cycle() { log->push_back("after"); }
};

constexpr InputTiming kTiming{50ms, 10ms};

TEST(LoopRunner, TimeoutBeforeTheFirstSampleIsNotMissingAfterItIs) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  FakeInput input{&log, {false, true, false, false}};
  InputCycle cycle{&log, {true}};
  run_on_input(StopAfter{6}, status, input, kTiming, stats, cycle, clock);
  EXPECT_EQ(log, (Log{"wait 50", "wait 50", "take", "stats 1", "after", "wait 10", "missing", "after", "wait 10",
                      "missing", "after"}));
  EXPECT_EQ(cycle.seen_at_between, (std::vector<bool>{false, false, true, true}));
}

TEST(LoopRunner, WaitForReturnReportsOneMissingSamplePerOutage) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  FakeInput input{&log, {true, false, false, true}};
  InputCycle cycle{&log, {true, true}, AfterMissing::wait_for_return};
  run_on_input(StopAfter{5}, status, input, kTiming, stats, cycle, clock);
  EXPECT_EQ(log, (Log{"wait 50", "take", "stats 1", "after", "wait 10", "missing", "after", "wait 50", "wait 50",
                      "take", "stats 2", "after"}));
}

TEST(LoopRunner, RefusedSamplesAloneBecomeMissingOnceTheTimeoutPassed) {
  Log log;
  FakeStatus status{&log};
  FakeClock clock{&log};
  clock.step = 0.003;  // every reading 3 ms later
  runtime::LoopStats stats(0.001);
  FakeInput input{&log, {true, true, true, true}};
  InputCycle cycle{&log, {true, false, false, false}};
  run_on_input(StopAfter{5}, status, input, kTiming, stats, cycle, clock);
  // Served at t = 3 ms (its statistics end at 6 ms); refused at 9 and 12 ms (within 10 ms of
  // it), at 15 ms the timeout has passed: missing, though data keeps arriving.
  EXPECT_EQ(log, (Log{"wait 50", "take", "stats 1", "after", "wait 10", "take", "wait 10", "take", "wait 10", "take",
                      "missing", "after"}));
}

TEST(LoopRunner, StopDuringTheWaitIsNotAMissingSample) {
  Fakes f;
  auto& [log, status, timer, clock, stats] = f;
  FakeInput input{&log, {true, false}};
  InputCycle cycle{&log, {true}};
  // Checks: loop 1, loop 2, then the check after the second (timed-out) wait says stop.
  run_on_input(StopAfter{2}, status, input, kTiming, stats, cycle, clock);
  EXPECT_EQ(log, (Log{"wait 50", "take", "stats 1", "after", "wait 10"}));
}

struct PollCycle {
  Log* log;
  std::vector<std::size_t> taken;
  std::size_t i = 0;
  std::size_t poll(double) {
    log->push_back("poll");
    return taken[i++];
  }
  void polled(std::size_t n, double) { log->push_back("polled " + std::to_string(n)); }
};

TEST(LoopRunner, PollingSleepsAfterAnEmptyPollOnlyAndThrottlesStatistics) {
  Log log;
  FakeStatus status{&log};
  FakeClock clock{&log};
  clock.step = 0.03;
  runtime::LoopStats stats(0.001);
  PollCycle cycle{&log, {2, 0, 0, 1}};
  run_polling(StopAfter{4}, status, PollTiming{1ms, 0.1}, stats, cycle, clock);
  // Origin 30 ms; every reading 30 ms later, a sleep 1 ms: polls end at 90, 150, 211 and 272 ms;
  // statistics when more than 100 ms passed since the origin or the last publication.
  EXPECT_EQ(log, (Log{"poll", "polled 2", "poll", "polled 0", "stats 2", "sleep", "poll", "polled 0", "sleep", "poll",
                      "polled 1", "stats 4"}));
}

TEST(FaultLatch, ReportsEachEdgeOnceInOrder) {
  Log log;
  FakeStatus status{&log};
  BasicFaultLatch<FakeStatus> latch(status);
  const FaultReport r{.code = 7, .detail = "d", .severity = signals::Severity::error, .event = "e",
                      .lifecycle = signals::Lifecycle::fault};
  EXPECT_FALSE(latch.clear("not raised"));
  EXPECT_TRUE(latch.raise(r, 1.0));
  EXPECT_FALSE(latch.raise(r, 2.0));
  EXPECT_FALSE(latch.raise({.code = 9, .event = "another"}, 3.0));  // one fault per edge
  EXPECT_TRUE(latch.raised());
  EXPECT_TRUE(latch.clear("back", signals::Lifecycle::active));
  EXPECT_FALSE(latch.clear("back", signals::Lifecycle::active));
  EXPECT_TRUE(latch.raise(r, 4.0));
  EXPECT_EQ(log, (Log{"fault 7", "event 7", "lifecycle", "fault 0", "lifecycle", "fault 7", "event 7", "lifecycle"}));
  EXPECT_EQ(status.lifecycles, (std::vector{signals::Lifecycle::fault, signals::Lifecycle::active, signals::Lifecycle::fault}));
}

TEST(FaultLatch, WithoutLifecycleLeavesItAndAssumeReportsNothing) {
  Log log;
  FakeStatus status{&log};
  BasicFaultLatch<FakeStatus> latch(status);
  EXPECT_TRUE(latch.raise({.code = 3, .event = "e"}, 0.0));
  latch.assume(false);  // cleared elsewhere
  EXPECT_FALSE(latch.clear("back"));
  latch.assume(true);
  EXPECT_FALSE(latch.raise({.code = 3, .event = "e"}, 0.0));
  EXPECT_EQ(log, (Log{"fault 3", "event 3"}));
}

}  // namespace
}  // namespace hdrive::service
