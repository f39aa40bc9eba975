#include "hdrive/runtime/realtime.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace {

using namespace hdrive::runtime;

TEST(Realtime, ValidationNamesTheProblem) {
  EXPECT_THROW(validate({SchedPolicy::fifo, 0, {}, false}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::rr, 100, {}, false}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::other, 5, {}, false}), std::invalid_argument);
  EXPECT_THROW(validate({SchedPolicy::other, 0, {-1}, false}), std::invalid_argument);
  EXPECT_NO_THROW(validate({SchedPolicy::fifo, 80, {0}, true}));
  try {
    validate({SchedPolicy::fifo, 0, {}, false});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1..99"), std::string::npos);
  }
}

TEST(Realtime, ParsePolicy) {
  EXPECT_EQ(parse_policy("fifo"), SchedPolicy::fifo);
  EXPECT_EQ(parse_policy("rr"), SchedPolicy::rr);
  EXPECT_EQ(parse_policy("other"), SchedPolicy::other);
  EXPECT_THROW((void)parse_policy("FIFO"), std::invalid_argument);
}

TEST(Realtime, DefaultSettingsApplyWithoutWarnings) {
  EXPECT_TRUE(apply_realtime(RealtimeConfig{}).empty());
}

TEST(Realtime, AffinityToCpuZeroTakesEffectOrWarns) {
  // CPU 0 exists on every machine; either it works or the refusal is reported, never thrown.
  const auto warnings = apply_realtime({SchedPolicy::other, 0, {0}, false});
  if (warnings.empty()) {
    cpu_set_t set;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof(set), &set), 0);
    EXPECT_TRUE(CPU_ISSET(0, &set));
    EXPECT_EQ(CPU_COUNT(&set), 1);
  }
}

}  // namespace
