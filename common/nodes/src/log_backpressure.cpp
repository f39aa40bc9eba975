#include "hdrive/nodes/log_backpressure.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hdrive::nodes {

ProgressReporter::ProgressReporter(std::uint64_t step, double period) : step_(step), period_(period) {
  if (step == 0) throw std::invalid_argument("ProgressReporter: step must be > 0");
  if (!(period > 0.0)) throw std::invalid_argument("ProgressReporter: period must be > 0 s");
}

std::optional<signals::LoggerProgress> ProgressReporter::update(std::optional<std::uint64_t> taken, bool queue_ok,
                                                                bool idle, double now) noexcept {
  signals::LoggerProgress next = last_;
  next.queue_ok = queue_ok;
  if (queue_ok && taken && *taken + 1 > next.recorded_until) next.recorded_until = *taken + 1;
  const bool due = !published_ || next.recorded_until >= last_.recorded_until + step_ ||
                   (idle && next.recorded_until > last_.recorded_until) ||
                   next.queue_ok != last_.queue_ok || now - published_at_ >= period_;
  if (!due) return std::nullopt;
  next.heartbeat = last_.heartbeat + (published_ ? 1 : 0);
  last_ = next;
  published_ = true;
  published_at_ = now;
  return next;
}

LogBackpressure::LogBackpressure(std::uint64_t window, std::size_t reporters) : window_(window), expected_(reporters) {
  if (window == 0) throw std::invalid_argument("LogBackpressure: window must be > 0 samples");
  if (reporters == 0 || reporters > kMaxReporters)
    throw std::invalid_argument("LogBackpressure: 1 to " + std::to_string(kMaxReporters) + " reporters");
}

void LogBackpressure::on_progress(const signals::LoggerProgress& p, std::uint64_t reporter) noexcept {
  std::size_t i = 0;
  while (i < known_ && reporters_[i].key != reporter) ++i;
  if (i == known_) {
    if (known_ == kMaxReporters) return;
    reporters_[known_++] = Reporter{reporter, 0};
  }
  if (p.recorded_until > reporters_[i].until) reporters_[i].until = p.recorded_until;
  if (known_ < expected_) return;  // a recorder that has not reported yet may have taken nothing
  std::uint64_t slowest = reporters_[0].until;
  for (std::size_t k = 1; k < known_; ++k) slowest = std::min(slowest, reporters_[k].until);
  if (slowest > recorded_until_) recorded_until_ = slowest;
}

bool LogBackpressure::may_publish(std::uint64_t seq) const noexcept { return seq < recorded_until_ + window_; }

}  // namespace hdrive::nodes
