// Paces a loop to absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep TIMER_ABSTIME), so
// execution-time jitter does not accumulate into drift. A late cycle is not "caught up" by a burst:
// when a deadline is already past, the next one is re-based (and the miss counted).
#pragma once

#include <cstdint>
#include <ctime>

namespace hdrive::runtime {

/// Seconds on CLOCK_MONOTONIC.
[[nodiscard]] double monotonic_now();

class PeriodicTimer {
 public:
  explicit PeriodicTimer(double period);
  /// Sleeps until the next deadline. Returns false when that deadline had already passed.
  bool wait_next();
  [[nodiscard]] std::uint64_t missed() const { return missed_; }
  [[nodiscard]] double period() const { return period_; }

 private:
  double period_;
  timespec next_{};
  std::uint64_t missed_ = 0;
};

}  // namespace hdrive::runtime
