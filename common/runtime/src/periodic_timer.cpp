#include "hdrive/runtime/periodic_timer.h"

#include <cerrno>
#include <cmath>

namespace hdrive::runtime {
namespace {

constexpr long kNsPerS = 1'000'000'000L;

void add_ns(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= kNsPerS) {
    t.tv_nsec -= kNsPerS;
    ++t.tv_sec;
  }
}

bool before(const timespec& a, const timespec& b) {
  return a.tv_sec < b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec < b.tv_nsec);
}

}  // namespace

double monotonic_now() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

PeriodicTimer::PeriodicTimer(double period) : period_(period) {
  clock_gettime(CLOCK_MONOTONIC, &next_);
}

bool PeriodicTimer::wait_next() {
  add_ns(next_, std::lround(period_ * 1e9));
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (before(next_, now)) {
    ++missed_;
    next_ = now;
    return false;
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
  }
  return true;
}

}  // namespace hdrive::runtime
