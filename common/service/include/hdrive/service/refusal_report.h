// RefusalReport: when to post an event about refused input, so a flood of bad samples gives one
// event at once and then at most one per `interval` (the count goes in the service's exit tally).
// Per-sample calls neither allocate nor throw.
#pragma once

#include <cstdint>

namespace hdrive::service {

class RefusalReport {
 public:
  RefusalReport() = default;
  explicit RefusalReport(double interval) : interval_(interval) {}
  /// One more refusal at time `now` [s]; true when it should be reported now.
  bool refused(double now) noexcept {
    ++count_;
    if (reported_ && now - last_ < interval_) return false;
    reported_ = true;
    last_ = now;
    return true;
  }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }

 private:
  double interval_ = 1.0;  // [s]
  bool reported_ = false;
  double last_ = 0.0;
  std::uint64_t count_ = 0;
};

}  // namespace hdrive::service
