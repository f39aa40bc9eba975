// The plant source's command gate: one writer obeyed, answers only to recent samples, in
// sequence; foreign writers refused, and a persistent one trips (nodes/command_gate.h).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hdrive/nodes/command_gate.h"

namespace hdrive::nodes {
namespace {

constexpr double kT = 5e-4;  // 2 kHz
const SenderId kServo{1, 0, 7};
const SenderId kIntruder{2, 0x1234, 99};

signals::CurrentCommand answer(std::uint64_t seq, std::uint64_t measured_seq) {
  signals::CurrentCommand c;
  c.seq = seq;
  c.measured_seq = measured_seq;
  c.t = static_cast<double>(measured_seq) * kT;
  c.enable = true;
  c.i_x = 0.1;
  return c;
}

/// The servo answering samples first..last (one command per sample, at each sample's time).
void run_servo(CommandGate& g, std::uint64_t first, std::uint64_t last) {
  for (std::uint64_t k = first; k <= last; ++k)
    ASSERT_EQ(g.check(answer(k + 1000, k), kServo, k, static_cast<double>(k) * kT), CommandVerdict::accepted) << k;
}

TEST(CommandGate, LocksOnTheFirstWriterAnsweringInSequenceAndRefusesEveryOther) {
  CommandGate g({});
  EXPECT_FALSE(g.locked());
  run_servo(g, 0, 9);
  EXPECT_TRUE(g.locked());
  EXPECT_EQ(g.obeyed(), kServo);
  EXPECT_EQ(g.locks(), 1u);
  // The intruder answers the very sample the servo answers next, correctly numbered.
  EXPECT_EQ(g.check(answer(5000, 10), kIntruder, 10, 10 * kT), CommandVerdict::foreign_writer);
  run_servo(g, 10, 20);  // the servo's own answer to sample 10 is still obeyed
  EXPECT_EQ(g.count(CommandVerdict::accepted), 21u);
  EXPECT_EQ(g.count(CommandVerdict::foreign_writer), 1u);
  EXPECT_EQ(g.refused(), 1u);
  EXPECT_FALSE(g.tripped());  // one stray command is refused, not a trip
}

TEST(CommandGate, TheIssuesIntruderNeverLocksNorIsObeyed) {
  // enable = 1, 5 A on every motor, sequence numbers far ahead of the servo's (issue 12).
  signals::CurrentCommand evil = answer(1'000'000'000, 1'000'000);
  evil.i_x = evil.i_y1 = evil.i_y2 = 5.0;
  CommandGate g({});
  EXPECT_EQ(g.check(evil, kIntruder, 100, 100 * kT), CommandVerdict::future);  // before any lock
  EXPECT_FALSE(g.locked());
  run_servo(g, 101, 110);
  EXPECT_EQ(g.obeyed(), kServo);
  EXPECT_EQ(g.check(evil, kIntruder, 110, 110 * kT), CommandVerdict::foreign_writer);
}

TEST(CommandGate, RefusesFutureStaleRepeatedAndBackwardAnswers) {
  CommandGateConfig cfg;
  cfg.max_age = 10;
  CommandGate g(cfg);
  run_servo(g, 0, 50);
  const double now = 51 * kT;
  EXPECT_EQ(g.check(answer(2000, 52), kServo, 51, now), CommandVerdict::future);     // not sent yet
  EXPECT_EQ(g.check(answer(2000, 40), kServo, 51, now), CommandVerdict::stale);      // 11 > max_age old
  EXPECT_EQ(g.check(answer(2000, 50), kServo, 51, now), CommandVerdict::out_of_sequence);  // 50 answered
  EXPECT_EQ(g.check(answer(1050, 51), kServo, 51, now), CommandVerdict::out_of_sequence);  // seq repeats
  EXPECT_EQ(g.check(answer(1049, 51), kServo, 51, now), CommandVerdict::out_of_sequence);  // seq backwards
  EXPECT_EQ(g.check(answer(1051, 51), kServo, 51, now), CommandVerdict::accepted);
  // A late answer (the servo skipped a sample) within max_age is obeyed.
  EXPECT_EQ(g.check(answer(1052, 53), kServo, 61, 61 * kT), CommandVerdict::accepted);
  EXPECT_EQ(g.count(CommandVerdict::future), 1u);
  EXPECT_EQ(g.count(CommandVerdict::stale), 1u);
  EXPECT_EQ(g.count(CommandVerdict::out_of_sequence), 3u);
}

TEST(CommandGate, TheServosDisablingLastWordForItsLastSampleIsObeyed) {
  CommandGate g({});
  run_servo(g, 0, 20);
  signals::CurrentCommand off = answer(1021, 20);  // next seq, the same sample, amplifiers off
  off.enable = false;
  EXPECT_EQ(g.check(off, kIntruder, 20, 20 * kT), CommandVerdict::foreign_writer);  // not from anyone else
  EXPECT_EQ(g.check(off, kServo, 20, 20 * kT), CommandVerdict::accepted);
  signals::CurrentCommand on = answer(1022, 20);  // an enabling repeat stays refused
  EXPECT_EQ(g.check(on, kServo, 20, 20 * kT), CommandVerdict::out_of_sequence);
}

TEST(CommandGate, AStaleOrFutureCommandNeverTakesTheLock) {
  CommandGate g({});
  EXPECT_EQ(g.check(answer(1, 200), kIntruder, 100, 0.05), CommandVerdict::future);
  EXPECT_EQ(g.check(answer(1, 50), kIntruder, 100, 0.05), CommandVerdict::stale);
  EXPECT_FALSE(g.locked());
  EXPECT_EQ(g.check(answer(1, 100), kServo, 100, 0.05), CommandVerdict::accepted);
  EXPECT_EQ(g.obeyed(), kServo);
}

TEST(CommandGate, APersistentForeignWriterTripsAfterForeignTrip) {
  CommandGateConfig cfg;
  cfg.foreign_trip = 0.05;
  CommandGate g(cfg);
  run_servo(g, 0, 10);
  // The intruder writes at 2 kHz from t = 10 T, interleaved with the servo's commands. The run
  // spans foreign_trip at its 101st command (100 periods after the first).
  for (std::uint64_t i = 0; i < 100; ++i) {
    const std::uint64_t k = 11 + i;
    const double now = static_cast<double>(k) * kT;
    ASSERT_EQ(g.check(answer(k + 1000, k), kServo, k, now), CommandVerdict::accepted) << i;
    ASSERT_EQ(g.check(answer(9, k), kIntruder, k, now), CommandVerdict::foreign_writer) << i;
  }
  EXPECT_FALSE(g.tripped());
  EXPECT_EQ(g.check(answer(9, 111), kIntruder, 111, 111 * kT), CommandVerdict::tripped);
  EXPECT_TRUE(g.tripped());
  // Tripped: not even the servo is obeyed until reset().
  EXPECT_EQ(g.check(answer(1111, 111), kServo, 111, 111 * kT), CommandVerdict::tripped);
  g.reset();
  EXPECT_FALSE(g.tripped());
  run_servo(g, 112, 120);  // the servo is locked again by its next valid command
  EXPECT_EQ(g.obeyed(), kServo);
}

TEST(CommandGate, StrayForeignCommandsFartherApartThanTheGapNeverTrip) {
  CommandGateConfig cfg;
  cfg.foreign_trip = 0.05;
  cfg.foreign_gap = 0.25;
  CommandGate g(cfg);
  std::uint64_t k = 0;
  for (int stray = 0; stray < 8; ++stray) {
    const std::uint64_t until = k + 600;  // 0.3 s of servo commands between two strays
    run_servo(g, k, until);
    EXPECT_EQ(g.check(answer(1, until), kIntruder, until, static_cast<double>(until) * kT), CommandVerdict::foreign_writer);
    k = until + 1;
  }
  EXPECT_FALSE(g.tripped());
  EXPECT_EQ(g.count(CommandVerdict::foreign_writer), 8u);
}

TEST(CommandGate, TwoForeignCommandsWithinTheGapButForeignTripApartTrip) {
  CommandGateConfig cfg;
  cfg.foreign_trip = 0.05;
  cfg.foreign_gap = 0.25;
  CommandGate g(cfg);
  run_servo(g, 0, 400);
  EXPECT_EQ(g.check(answer(1, 300), kIntruder, 300, 300 * kT), CommandVerdict::foreign_writer);
  EXPECT_EQ(g.check(answer(2, 400), kIntruder, 400, 400 * kT), CommandVerdict::tripped);  // 0.05 s later
}

TEST(CommandGate, TheLockLapsesOnlyAfterTheServoFellSilent) {
  CommandGateConfig cfg;
  cfg.lock_lapse = 5e-3;  // 10 samples
  CommandGate g(cfg);
  run_servo(g, 0, 100);
  const SenderId restarted{1, 0, 8};
  // 10 samples of silence: still locked.
  EXPECT_EQ(g.check(answer(1, 110), restarted, 110, 110 * kT), CommandVerdict::foreign_writer);
  // 11: the lock lapsed, the restarted servo (a new writer) is locked by its first valid answer.
  EXPECT_EQ(g.check(answer(1, 111), restarted, 111, 111 * kT), CommandVerdict::accepted);
  EXPECT_EQ(g.obeyed(), restarted);
  EXPECT_EQ(g.locks(), 2u);
  EXPECT_EQ(g.check(answer(1101, 112), kServo, 112, 112 * kT), CommandVerdict::foreign_writer);
}

TEST(CommandGate, TheSameWriterLockedAgainAfterALapseIsNotANewWriter) {
  CommandGateConfig cfg;
  cfg.lock_lapse = 5e-3;
  CommandGate g(cfg);
  run_servo(g, 0, 100);
  // The plant source itself stalled 20 ms: the lapse frees the lock, the servo takes it again.
  EXPECT_EQ(g.check(answer(1140, 140), kServo, 140, 140 * kT), CommandVerdict::accepted);
  EXPECT_EQ(g.locks(), 1u);
  EXPECT_EQ(g.check(answer(1140, 141), kServo, 141, 141 * kT), CommandVerdict::out_of_sequence);  // seq still checked
}

TEST(CommandGate, ReleaseLocksTheNextValidWriter) {
  CommandGate g({});
  run_servo(g, 0, 10);
  g.release();
  EXPECT_EQ(g.check(answer(1, 11), kIntruder, 11, 11 * kT), CommandVerdict::accepted);
  EXPECT_EQ(g.obeyed(), kIntruder);
  EXPECT_EQ(g.check(answer(1011, 11), kServo, 11, 11 * kT), CommandVerdict::foreign_writer);
}

TEST(CommandGate, RefusesAnInvalidConfiguration) {
  EXPECT_THROW(CommandGate({.lock_lapse = 0.0}), std::invalid_argument);
  EXPECT_THROW(CommandGate({.foreign_trip = -1.0}), std::invalid_argument);
  EXPECT_THROW(CommandGate({.foreign_gap = std::nan("")}), std::invalid_argument);
}

TEST(CommandGate, VerdictNames) {
  EXPECT_STREQ(to_string(CommandVerdict::foreign_writer), "foreign_writer");
  EXPECT_STREQ(to_string(CommandVerdict::out_of_sequence), "out_of_sequence");
}

}  // namespace
}  // namespace hdrive::nodes
