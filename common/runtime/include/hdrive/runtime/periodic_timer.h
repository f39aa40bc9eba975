// Paces a loop to absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep TIMER_ABSTIME), so
// execution-time jitter does not accumulate into drift. The deadlines lie on one grid,
// t0 + k T. A late cycle is not "caught up" by a burst: deadlines already past are skipped
// (and counted), and the loop sleeps until the next one on the grid, as Xenomai's
// rt_task_wait_period does. Why the grid and not "now + T": a sample published late still gets
// the rest of its period for its answer (docs/performance.md "Closed loop").
#pragma once

#include <cstdint>
#include <ctime>

namespace hdrive::runtime {

/// Seconds on CLOCK_MONOTONIC.
[[nodiscard]] double monotonic_now();

/// The next deadline of a grid of period `period_ns` after the deadline `last_ns` [ns], seen at
/// `now_ns`: last + T when that has not passed, else the first grid point after now, with the
/// grid points passed in between counted in `skipped`.
struct GridStep {
  std::int64_t deadline_ns = 0;
  std::uint64_t skipped = 0;
};
[[nodiscard]] GridStep next_on_grid(std::int64_t last_ns, std::int64_t now_ns, std::int64_t period_ns) noexcept;

class PeriodicTimer {
 public:
  explicit PeriodicTimer(double period);
  /// Sleeps until the next deadline on the grid. Returns false when deadlines had passed and
  /// were skipped (counted in missed()).
  bool wait_next();
  /// The deadline the last wait_next() slept until [s, CLOCK_MONOTONIC].
  [[nodiscard]] double deadline() const;
  /// The deadline wait_next() would sleep until if called now [s].
  [[nodiscard]] double upcoming() const;
  [[nodiscard]] std::uint64_t missed() const { return missed_; }
  [[nodiscard]] double period() const { return period_; }

 private:
  double period_;
  std::int64_t period_ns_;
  std::int64_t next_ns_;  ///< the last deadline slept until (the start time before the first)
  std::uint64_t missed_ = 0;
};

}  // namespace hdrive::runtime
