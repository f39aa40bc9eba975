#include "hdrive/runtime/periodic_timer.h"

#include <cerrno>
#include <cmath>

namespace hdrive::runtime {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

}  // namespace

double monotonic_now() { return 1e-9 * static_cast<double>(now_ns()); }

GridStep next_on_grid(std::int64_t last_ns, std::int64_t now_ns, std::int64_t period_ns) noexcept {
  const std::int64_t next = last_ns + period_ns;
  if (now_ns <= next) return {next, 0};
  // Grid points last + k T with k >= 1 that are <= now have passed: k = 1 .. (now - last) / T.
  const std::int64_t passed = (now_ns - last_ns) / period_ns;
  return {last_ns + (passed + 1) * period_ns, static_cast<std::uint64_t>(passed)};
}

PeriodicTimer::PeriodicTimer(double period)
    : period_(period), period_ns_(std::llround(period * 1e9)), next_ns_(now_ns()) {}

bool PeriodicTimer::wait_next() {
  const GridStep step = next_on_grid(next_ns_, now_ns(), period_ns_);
  next_ns_ = step.deadline_ns;
  missed_ += step.skipped;
  const timespec until{static_cast<time_t>(next_ns_ / kNsPerS), static_cast<long>(next_ns_ % kNsPerS)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
  return step.skipped == 0;
}

double PeriodicTimer::deadline() const { return 1e-9 * static_cast<double>(next_ns_); }

double PeriodicTimer::upcoming() const {
  return 1e-9 * static_cast<double>(next_on_grid(next_ns_, now_ns(), period_ns_).deadline_ns);
}

}  // namespace hdrive::runtime
