// The deadline grid of runtime::PeriodicTimer (next_on_grid), checked on exact integer times:
// the timer's behaviour after an overrun follows from it, without a timed assertion.
#include "hdrive/runtime/periodic_timer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using hdrive::runtime::next_on_grid;

constexpr std::int64_t kT = 500'000;  // [ns] 2 kHz

TEST(NextOnGrid, OnTimeIsOnePeriodLater) {
  const auto s = next_on_grid(1'000'000, 1'200'000, kT);
  EXPECT_EQ(s.deadline_ns, 1'500'000);
  EXPECT_EQ(s.skipped, 0u);
}

TEST(NextOnGrid, ExactlyAtTheNextDeadlineIsStillOnTime) {
  const auto s = next_on_grid(1'000'000, 1'500'000, kT);
  EXPECT_EQ(s.deadline_ns, 1'500'000);
  EXPECT_EQ(s.skipped, 0u);
}

TEST(NextOnGrid, AnOverrunSkipsThePassedDeadlinesAndStaysOnTheGrid) {
  // Woken 1.07 ms after the deadline 1.0 ms: 1.5 and 2.0 ms have passed, 2.5 ms is next.
  const auto s = next_on_grid(1'000'000, 2'070'000, kT);
  EXPECT_EQ(s.deadline_ns, 2'500'000);
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ((s.deadline_ns - 1'000'000) % kT, 0);
}

TEST(NextOnGrid, JustPastTheNextDeadlineSkipsOne) {
  const auto s = next_on_grid(1'000'000, 1'500'001, kT);
  EXPECT_EQ(s.deadline_ns, 2'000'000);
  EXPECT_EQ(s.skipped, 1u);
}

TEST(NextOnGrid, ALongStallSkipsEveryPassedDeadline) {
  // 1 s asleep at 2 kHz: 2000 grid points passed, the next one is after now.
  const std::int64_t last = 7'000'000'000;
  const auto s = next_on_grid(last, last + 1'000'000'000 + 1, kT);
  EXPECT_EQ(s.skipped, 2000u);
  EXPECT_GT(s.deadline_ns, last + 1'000'000'000);
  EXPECT_LE(s.deadline_ns, last + 1'000'000'000 + kT);
}

TEST(PeriodicTimer, DeadlinesLieOnTheGridOfItsStart) {
  hdrive::runtime::PeriodicTimer timer(0.001);
  (void)timer.wait_next();
  const double first = timer.deadline();
  const std::uint64_t missed_before = timer.missed();
  (void)timer.wait_next();
  (void)timer.wait_next();
  // Whatever the machine's wake-up latency, two waits later the deadline is first + k periods,
  // k = 2 plus the deadlines skipped on the way (a delay before the first wait is not among them).
  // (The quotient of two deadlines in seconds carries rounding: 1.9999999999 is 2 periods.)
  const double k = (timer.deadline() - first) / 0.001;
  EXPECT_NEAR(k, std::round(k), 1e-6);
  EXPECT_GE(std::round(k), 2.0);
  EXPECT_EQ(timer.missed() - missed_before, static_cast<std::uint64_t>(std::round(k)) - 2);
}

}  // namespace
