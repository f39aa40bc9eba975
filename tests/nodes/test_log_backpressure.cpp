// Lockstep back-pressure: the logger's progress reports and the plant source's hold.
#include <gtest/gtest.h>

#include <stdexcept>

#include "hdrive/nodes/log_backpressure.h"

namespace hdrive::nodes {
namespace {

TEST(ProgressReporter, FirstUpdatePublishesThenEveryStepOrPeriod) {
  ProgressReporter r(16, 0.1);
  auto first = r.update(std::nullopt, true, false, 0.0);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->recorded_until, 0u);  // nothing recorded yet
  EXPECT_EQ(first->heartbeat, 0u);
  EXPECT_FALSE(r.update(14, true, false, 0.01));  // 15 recorded: below the step
  auto stepped = r.update(15, true, false, 0.02);  // 16 recorded
  ASSERT_TRUE(stepped);
  EXPECT_EQ(stepped->recorded_until, 16u);
  EXPECT_EQ(stepped->heartbeat, 1u);
  EXPECT_FALSE(r.update(16, true, false, 0.05));
  auto periodic = r.update(16, true, false, 0.121);  // the period passed: 17 recorded
  ASSERT_TRUE(periodic);
  EXPECT_EQ(periodic->recorded_until, 17u);
  EXPECT_EQ(periodic->heartbeat, 2u);
}

TEST(ProgressReporter, HoldsProgressWhileTheFileWriterLags) {
  ProgressReporter r(16, 0.1);
  (void)r.update(99, true, false, 0.0);
  auto lag = r.update(500, false, false, 0.001);  // the change of queue_ok is published at once
  ASSERT_TRUE(lag);
  EXPECT_FALSE(lag->queue_ok);
  EXPECT_EQ(lag->recorded_until, 100u);  // held where it was
  auto still = r.update(900, false, false, 0.2);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->recorded_until, 100u);
  auto caught_up = r.update(900, true, false, 0.201);
  ASSERT_TRUE(caught_up);
  EXPECT_TRUE(caught_up->queue_ok);
  EXPECT_EQ(caught_up->recorded_until, 901u);
}

TEST(ProgressReporter, NeverGoesBackwards) {
  ProgressReporter r(1, 0.1);
  (void)r.update(50, true, false, 0.0);
  auto older = r.update(10, true, false, 1.0);  // a late joiner's older sample
  ASSERT_TRUE(older);
  EXPECT_EQ(older->recorded_until, 51u);
}

TEST(LogBackpressure, HoldsASampleAWindowAheadOfTheLog) {
  LogBackpressure bp(64);
  EXPECT_TRUE(bp.may_publish(0));
  EXPECT_TRUE(bp.may_publish(63));
  EXPECT_FALSE(bp.may_publish(64));  // nothing recorded yet
  signals::LoggerProgress p;
  p.recorded_until = 10;
  bp.on_progress(p);
  EXPECT_TRUE(bp.may_publish(73));
  EXPECT_FALSE(bp.may_publish(74));
  p.recorded_until = 5;  // out of date: ignored
  bp.on_progress(p);
  EXPECT_EQ(bp.recorded_until(), 10u);
}

TEST(ProgressReporter, AnIdleLoggerReportsAnyAdvance) {
  ProgressReporter r(16, 0.1);
  (void)r.update(9, true, false, 0.0);
  EXPECT_FALSE(r.update(12, true, false, 0.001));  // busy, 3 samples on: waits for the step
  auto idle = r.update(12, true, true, 0.002);      // took everything there was
  ASSERT_TRUE(idle);
  EXPECT_EQ(idle->recorded_until, 13u);
  EXPECT_FALSE(r.update(12, true, true, 0.003));  // idle without an advance: nothing new to say
}

TEST(LogBackpressure, ReporterAndHoldNeverDeadlock) {
  // The plant source stops at the first sample it may not publish, with a window (6, for the
  // default fast-path depth 8) below the reporter's step; the logger then takes everything
  // before it, goes idle, and its report must release that sample at once.
  ProgressReporter r(16, 0.1);
  LogBackpressure bp(6);
  std::uint64_t seq = 0;
  double t = 0.0;
  for (int round = 0; round < 100; ++round) {
    while (bp.may_publish(seq)) ++seq;  // publishes 0..seq-1, the logger has not reported yet
    if (auto busy = r.update(seq - 1, true, false, t += 1e-5)) bp.on_progress(*busy);  // taken while busy
    if (auto idle = r.update(seq - 1, true, true, t += 1e-5)) bp.on_progress(*idle);   // then nothing new
    ASSERT_TRUE(bp.may_publish(seq)) << "no report released sample " << seq;
  }
  EXPECT_GE(seq, 100u * 6u);
}

TEST(LogBackpressure, EveryRecorderMustHaveTakenASample) {
  // The logger and hdrive-telemetry both report; the slower one holds the plant source.
  LogBackpressure bp(8, 2);
  signals::LoggerProgress p;
  p.recorded_until = 100;
  bp.on_progress(p, 11);  // the logger
  EXPECT_EQ(bp.recorded_until(), 0u) << "telemetry has not reported: it may have taken nothing";
  EXPECT_FALSE(bp.may_publish(8));
  p.recorded_until = 40;
  bp.on_progress(p, 22);  // telemetry, behind
  EXPECT_EQ(bp.recorded_until(), 40u);
  EXPECT_TRUE(bp.may_publish(47));
  EXPECT_FALSE(bp.may_publish(48));
  p.recorded_until = 120;
  bp.on_progress(p, 22);  // telemetry overtakes: the logger (100) holds now
  EXPECT_EQ(bp.recorded_until(), 100u);
  p.recorded_until = 30;
  bp.on_progress(p, 11);  // an old report of the logger changes nothing
  EXPECT_EQ(bp.recorded_until(), 100u);
}

TEST(LogBackpressure, RejectsBadSettings) {
  EXPECT_THROW(LogBackpressure(0), std::invalid_argument);
  EXPECT_THROW(LogBackpressure(8, 0), std::invalid_argument);
  EXPECT_THROW(LogBackpressure(8, LogBackpressure::kMaxReporters + 1), std::invalid_argument);
  EXPECT_THROW(ProgressReporter(0, 0.1), std::invalid_argument);
  EXPECT_THROW(ProgressReporter(16, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hdrive::nodes
