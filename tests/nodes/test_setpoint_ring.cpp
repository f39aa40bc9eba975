// SetpointRing: the servo's choice of set-point for sample k under both timings (set-point for
// the same sample, or sent one sample early), ties, future and stale claims, and the lockstep
// wait condition covers().
#include "hdrive/nodes/setpoint_ring.h"

#include <gtest/gtest.h>

namespace hdrive::nodes {
namespace {

/// A set-point for sample `for_sample`; `seq` (the supervisor's cycle) tells arrivals apart.
signals::ServoSetpoint sp(std::uint64_t for_sample, std::uint64_t seq, bool enable = true) {
  signals::ServoSetpoint s;
  s.seq = seq;
  s.measured_seq = for_sample;
  s.enable = s.valid = enable;
  return s;
}

TEST(SetpointRing, EmptyGivesNothingAndCoversNothing) {
  const SetpointRing r;
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.select(0), nullptr);
  EXPECT_FALSE(r.covers(0));
}

TEST(SetpointRing, AnEarlySetpointForTheNextSampleNeverDisplacesTheOneForThisSample) {
  // Two-hop timing: the set-point for k+1 (sent with sample k) arrives before the servo answers k.
  SetpointRing r;
  r.push(sp(5, 1));
  r.push(sp(6, 2));
  ASSERT_NE(r.select(5), nullptr);
  EXPECT_EQ(r.select(5)->seq, 1u);
  EXPECT_EQ(r.select(6)->seq, 2u);
  // A sample with no set-point of its own (the supervisor is late): the newest one before it.
  EXPECT_EQ(r.select(9)->seq, 2u);
}

TEST(SetpointRing, SameSampleTimingPicksExactlyTheSetpointOfTheSample) {
  SetpointRing r;
  for (std::uint64_t k = 0; k < 10; ++k) {
    r.push(sp(k, k + 1));
    ASSERT_TRUE(r.covers(k));
    EXPECT_FALSE(r.covers(k + 1));
    EXPECT_EQ(r.select(k)->measured_seq, k);
  }
}

TEST(SetpointRing, OnATieTheLaterArrivalWins) {
  // The supervisor's disable after a missing sample is stamped for the sample the enabled
  // set-point was sent for: it must replace it.
  SetpointRing r;
  r.push(sp(7, 1, true));
  r.push(sp(7, 2, false));
  EXPECT_EQ(r.select(7)->seq, 2u);
  EXPECT_FALSE(r.select(7)->enable);
  EXPECT_EQ(r.select(8)->seq, 2u);
}

TEST(SetpointRing, NothingForThisSampleOrEarlierGivesTheNewestArrival) {
  // The first sample under two-hop timing: only the set-point for sample 1 exists. A set-point
  // claiming a future sample is returned too; its measured_seq ahead makes ServoNode hold.
  SetpointRing r;
  r.push(sp(1, 1, false));
  EXPECT_TRUE(r.covers(0));
  ASSERT_NE(r.select(0), nullptr);
  EXPECT_EQ(r.select(0)->seq, 1u);
  r.push(sp(1000, 2));
  EXPECT_EQ(r.select(0)->seq, 2u);
  EXPECT_EQ(r.select(1)->seq, 1u);  // the one for sample 1 is still there
}

TEST(SetpointRing, KeepsOnlyTheNewestArrivals) {
  SetpointRing r;
  r.push(sp(3, 1));
  for (std::uint64_t i = 0; i < SetpointRing::kSize; ++i) r.push(sp(100 + i, 2 + i));
  // The set-point for sample 3 has been pushed out: nothing <= 3 is left, the newest comes back.
  EXPECT_EQ(r.select(3)->seq, 1u + SetpointRing::kSize);
  EXPECT_EQ(r.select(100)->measured_seq, 100u);
  // After a swap to a source counting from 0 the old source's set-points leave the same way.
  for (std::uint64_t i = 0; i < SetpointRing::kSize; ++i) r.push(sp(i + 1, 10 + i));
  EXPECT_FALSE(r.covers(SetpointRing::kSize + 1));
  EXPECT_EQ(r.select(2)->measured_seq, 2u);
}

TEST(SetpointWait, AQuarterPeriodInRealTimeUnderTheVirtualModelHalfAPeriodWithMeasuredFeedback) {
  const auto lead = [](FeedbackSource f) { return setpoint_lead(f); };
  EXPECT_EQ(setpoint_wait(false, lead(FeedbackSource::virtual_model), 5e-4, 2.0), 1.25e-4);
  EXPECT_EQ(setpoint_wait(false, lead(FeedbackSource::measured), 5e-4, 2.0), 2.5e-4);
  EXPECT_EQ(setpoint_wait(true, lead(FeedbackSource::virtual_model), 5e-4, 2.0), 2.0);
  EXPECT_EQ(setpoint_wait(true, lead(FeedbackSource::measured), 5e-4, 2.0), 2.0);
}

}  // namespace
}  // namespace hdrive::nodes
