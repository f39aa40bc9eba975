// Loop statistics every service publishes in its status: period, execution time, overruns.
// Pure bookkeeping on timestamps the caller supplies, so it is testable without a clock.
#pragma once

#include <cstdint>

namespace hdrive::runtime {

struct LoopStatsSnapshot {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;  ///< cycles whose execution time exceeded the nominal period
  double period_mean = 0.0;    ///< [s] mean time between cycle starts
  double period_max = 0.0;     ///< [s]
  double exec_mean = 0.0;      ///< [s] mean time from cycle start to cycle end
  double exec_max = 0.0;       ///< [s]
};

/// Accumulates cycle timings. Allocation-free; not thread-safe (owned by the loop thread).
class LoopStats {
 public:
  explicit LoopStats(double nominal_period) : nominal_period_(nominal_period) {}

  /// Records one cycle that started at `start` and finished at `end` [s, any monotonic origin].
  void record(double start, double end);
  /// Starts a new averaging window (maxima and means), keeping the cycle and overrun totals.
  void reset_window();
  [[nodiscard]] LoopStatsSnapshot snapshot() const;
  [[nodiscard]] double nominal_period() const { return nominal_period_; }

 private:
  double nominal_period_;
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t window_cycles_ = 0;
  std::uint64_t window_periods_ = 0;
  double last_start_ = 0.0;
  bool has_last_ = false;
  double period_sum_ = 0.0;
  double period_max_ = 0.0;
  double exec_sum_ = 0.0;
  double exec_max_ = 0.0;
};

}  // namespace hdrive::runtime
