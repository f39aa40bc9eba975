// Bit-identity of two closed-loop samples, message by message (message_bits.h).
#pragma once

#include <gtest/gtest.h>

#include <cstddef>

#include "hdrive/sim/closed_loop.h"
#include "message_bits.h"

namespace hdrive::sim {

inline void expect_same_bits(const SampleRecord& a, const SampleRecord& b, std::size_t k) {
  using test::message_bits;
  ASSERT_EQ(message_bits(a.measured), message_bits(b.measured)) << "sample " << k;
  ASSERT_EQ(message_bits(a.setpoint), message_bits(b.setpoint)) << "sample " << k;
  ASSERT_EQ(message_bits(a.supervisor), message_bits(b.supervisor)) << "sample " << k;
  ASSERT_EQ(message_bits(a.servo), message_bits(b.servo)) << "sample " << k;
  ASSERT_EQ(message_bits(a.command), message_bits(b.command)) << "sample " << k;
  ASSERT_EQ(message_bits(a.truth), message_bits(b.truth)) << "sample " << k;
}

}  // namespace hdrive::sim
