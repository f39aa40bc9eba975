#include "hdrive/runtime/loop_stats.h"

#include <algorithm>

namespace hdrive::runtime {

void LoopStats::record(double start, double end) {
  const double exec = end - start;
  ++cycles_;
  ++window_cycles_;
  if (exec > nominal_period_) ++overruns_;
  exec_sum_ += exec;
  exec_max_ = std::max(exec_max_, exec);
  if (has_last_) {
    const double period = start - last_start_;
    period_sum_ += period;
    period_max_ = std::max(period_max_, period);
    ++window_periods_;
  }
  last_start_ = start;
  has_last_ = true;
}

void LoopStats::reset_window() {
  window_cycles_ = 0;
  window_periods_ = 0;
  period_sum_ = period_max_ = exec_sum_ = exec_max_ = 0.0;
}

LoopStatsSnapshot LoopStats::snapshot() const {
  LoopStatsSnapshot s;
  s.cycles = cycles_;
  s.overruns = overruns_;
  s.period_mean = window_periods_ ? period_sum_ / static_cast<double>(window_periods_) : 0.0;
  s.period_max = period_max_;
  s.exec_mean = window_cycles_ ? exec_sum_ / static_cast<double>(window_cycles_) : 0.0;
  s.exec_max = exec_max_;
  return s;
}

}  // namespace hdrive::runtime
