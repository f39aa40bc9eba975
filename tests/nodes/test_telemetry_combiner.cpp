// TelemetryCombiner (nodes/telemetry_combiner.h, used by hdrive-telemetry): which measured samples become hdrive/telemetry samples
// (the first at or after each 1/rate instant of the source clock) and that each carries the
// supervisor and servo parts of its own measured sample, whatever order the parts arrive in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hdrive/nodes/telemetry_combiner.h"

namespace hdrive::nodes {
namespace {

signals::MeasuredState measured(std::uint64_t seq, double fs) {
  signals::MeasuredState m;
  m.seq = seq;
  m.t = static_cast<double>(seq) / fs;
  m.x = 0.001 * static_cast<double>(seq);
  m.theta = -0.5 * static_cast<double>(seq);
  m.source = signals::PlantSource::sim;
  return m;
}
signals::SupervisorTelemetry supervisor(std::uint64_t seq) {
  signals::SupervisorTelemetry s;
  s.measured_seq = seq;
  s.r_x_ref = 3.0 * static_cast<double>(seq);
  s.state = signals::SupervisorState::running;
  return s;
}
signals::ServoTelemetry servo(std::uint64_t seq) {
  signals::ServoTelemetry s;
  s.measured_seq = seq;
  s.i_y2 = 7.0 * static_cast<double>(seq);
  return s;
}

TEST(TelemetryCombiner, RejectsBadRate) {
  EXPECT_THROW(TelemetryCombiner(0.0, true, true), std::invalid_argument);
  EXPECT_THROW(TelemetryCombiner(-1.0, true, true), std::invalid_argument);
  EXPECT_THROW(TelemetryCombiner(NAN, true, true), std::invalid_argument);
}

TEST(TelemetryCombiner, OnlyMeasuredDecimatesAtRate) {
  const double fs = 2000.0, rate = 100.0;
  TelemetryCombiner c(rate, false, false);
  std::vector<signals::Telemetry> out;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    if (auto s = c.on_measured(measured(k, fs))) out.push_back(*s);
    if (auto s = c.take_complete()) out.push_back(*s);
  }
  ASSERT_EQ(out.size(), 100u);  // 1 s at 100 Hz: instants 0, 0.01, ..., 0.99
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].seq, i);
    EXPECT_EQ(out[i].measured_seq, 20 * i);  // fs / rate = 20 samples apart
    EXPECT_DOUBLE_EQ(out[i].x, 0.001 * static_cast<double>(20 * i));
    EXPECT_EQ(out[i].source, signals::PlantSource::sim);
  }
}

// Seeded property test: parts arrive late by a random number of measured samples (up to 30) and
// in random order; every sample must carry exactly its own measured sample's parts.
TEST(TelemetryCombiner, PartsOfTheSameSampleWhateverTheirOrder) {
  const double fs = 1000.0, rate = 30.0;  // not a divisor: instants fall between samples
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> delay(0, 30);
  TelemetryCombiner c(rate, true, true);
  struct Part {
    std::uint64_t due, seq;
    bool is_servo;
  };
  std::vector<Part> queue;
  std::vector<signals::Telemetry> out;
  const std::uint64_t n = 3000;
  for (std::uint64_t k = 0; k < n + 40; ++k) {
    if (k < n) {
      if (auto s = c.on_measured(measured(k, fs))) out.push_back(*s);
      queue.push_back({k + static_cast<std::uint64_t>(delay(rng)), k, false});
      queue.push_back({k + static_cast<std::uint64_t>(delay(rng)), k, true});
    }
    std::shuffle(queue.begin(), queue.end(), rng);
    std::vector<Part> later;
    for (const Part& p : queue) {
      if (p.due > k) {
        later.push_back(p);
      } else if (p.is_servo) {
        c.on_servo(servo(p.seq));
      } else {
        c.on_supervisor(supervisor(p.seq));
      }
    }
    queue.swap(later);
    if (auto s = c.take_complete()) out.push_back(*s);
  }
  // Independently: the first sample at or after each instant j / rate.
  std::vector<std::uint64_t> expected;
  for (std::uint64_t j = 0;; ++j) {
    const auto k = static_cast<std::uint64_t>(std::ceil(static_cast<double>(j) / rate * fs - 1e-6));
    if (k >= n) break;
    expected.push_back(k);
  }
  ASSERT_EQ(out.size(), expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].measured_seq, expected[i]) << i;
    EXPECT_DOUBLE_EQ(out[i].r_x_ref, 3.0 * static_cast<double>(expected[i])) << i;
    EXPECT_DOUBLE_EQ(out[i].i_y2, 7.0 * static_cast<double>(expected[i])) << i;
    EXPECT_EQ(out[i].state, signals::SupervisorState::running);
  }
}

}  // namespace
}  // namespace hdrive::nodes

namespace hdrive::nodes {
namespace {

TEST(TelemetryCombiner, SetRateKeepsTheDueInstantAndFollowsTheNewRate) {
  constexpr double fs = 1000.0;
  TelemetryCombiner c(100.0, false, false);  // every 10th sample
  std::vector<std::uint64_t> out;
  for (std::uint64_t k = 0; k < 25; ++k) {
    if (k == 15) c.set_rate(50.0);  // instant 20 is due; then every 20th
    if (c.on_measured(measured(k, fs))) out.push_back(k);
    if (auto s = c.take_complete()) out.push_back(s->measured_seq);
  }
  for (std::uint64_t k = 25; k < 81; ++k) {
    (void)c.on_measured(measured(k, fs));
    if (auto s = c.take_complete()) out.push_back(s->measured_seq);
  }
  EXPECT_EQ(out, (std::vector<std::uint64_t>{0, 10, 20, 40, 60, 80}));
  EXPECT_DOUBLE_EQ(c.period(), 0.02);
}

}  // namespace
}  // namespace hdrive::nodes
