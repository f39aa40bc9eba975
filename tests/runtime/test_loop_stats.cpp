#include "hdrive/runtime/loop_stats.h"

#include <gtest/gtest.h>

namespace {

using hdrive::runtime::LoopStats;

TEST(LoopStats, MeansMaximaAndOverrunsFromSyntheticTimestamps) {
  LoopStats stats(1e-3);
  // Starts at 0, 1.0, 2.5, 3.5 ms; executions 0.2, 1.5 (overrun), 0.1, 0.3 ms.
  stats.record(0.0, 0.2e-3);
  stats.record(1.0e-3, 2.5e-3);
  stats.record(2.5e-3, 2.6e-3);
  stats.record(3.5e-3, 3.8e-3);
  const auto s = stats.snapshot();
  EXPECT_EQ(s.cycles, 4u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_NEAR(s.period_mean, 3.5e-3 / 3.0, 1e-15);
  EXPECT_NEAR(s.period_max, 1.5e-3, 1e-15);
  EXPECT_NEAR(s.exec_mean, (0.2 + 1.5 + 0.1 + 0.3) * 1e-3 / 4.0, 1e-15);
  EXPECT_NEAR(s.exec_max, 1.5e-3, 1e-15);
}

TEST(LoopStats, WindowResetKeepsTotals) {
  LoopStats stats(1e-3);
  stats.record(0.0, 2e-3);
  stats.reset_window();
  stats.record(1e-3, 1.1e-3);
  stats.record(2e-3, 2.1e-3);
  const auto s = stats.snapshot();
  EXPECT_EQ(s.cycles, 3u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_NEAR(s.exec_max, 0.1e-3, 1e-15);
  EXPECT_NEAR(s.period_mean, 1e-3, 1e-15);
}

}  // namespace
