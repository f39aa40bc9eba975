// MeasuredIntake: a loop's hdrive/measured_state reader behind a WriterLock (nodes/writer_lock.h,
// docs/safety.md): the servo and the supervisor follow one plant-source writer. A sample from a
// second writer claiming the locked writer's source is refused (an impostor: its positions would
// drive the currents); a sample of another source goes to the node, which adopts a new source
// only while nothing drives (a swap), and then moves the lock. A sample whose source no IDL
// enumerator names (a foreign Fast DDS writer can send any 32-bit value; signals/valid_enums.h) is
// refused first, whoever wrote it: it never reaches the node, the lock or the source it follows.
// Refusals are counted per cause and reported (the first, then at most one event per second, with
// the count so far). Per-sample calls neither allocate nor throw.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>

#include "hdrive/nodes/writer_lock.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/service/refusal_report.h"
#include "hdrive/service/sender.h"
#include "hdrive/service/status_reporter.h"
#include "hdrive/signals/event_codes.h"
#include "hdrive/signals/messages.h"
#include "hdrive/signals/valid_enums.h"

namespace hdrive::service {

class MeasuredIntake {
 public:
  /// `lapse` [s]: the locked writer silent this long frees the lock (the loop's sample timeout,
  /// after which it has made its outputs safe). `event_code`: the service's code for the event.
  MeasuredIntake(double lapse, StatusReporter& status, signals::EventCode event_code)
      : lock_({.lapse = lapse}), status_(status), code_(signals::code(event_code)) {}

  /// Takes every pending sample; f(const MeasuredState&, const nodes::SenderId&) for each one
  /// not refused, oldest first. Returns how many were passed on.
  template <typename F>
  std::size_t take(Subscriber<signals::MeasuredState>& measured, double now, F&& f) noexcept {
    std::size_t passed = 0;
    measured.take_each_from([&](const signals::MeasuredState& s, const transport::WriterId& w) {
      if (!signals::valid_enums(s)) {
        if (invalid_.refused(now)) {
          std::snprintf(text_.data(), text_.size(),
                        "measured state refused: source %d is no plant source the IDL names (%llu such samples)",
                        static_cast<int>(s.source), static_cast<unsigned long long>(invalid_.count()));
          status_.post_event(signals::Severity::warning, code_, text_.data(), s.t);
        }
        return;
      }
      const nodes::SenderId from = sender_of(w);
      if (s.source == source_ && lock_.foreign(from, now)) {
        if (refusals_.refused(now)) {
          status_.post_event(signals::Severity::warning, code_,
                             "measured state refused: a second writer claims the plant source this loop follows", s.t);
        }
        return;
      }
      ++passed;
      f(s, from);
    });
    return passed;
  }
  /// The node used sample `m` of `from` at `now`: lock on its writer (moved on a change of source).
  void accepted(const signals::MeasuredState& m, const nodes::SenderId& from, double now) noexcept {
    if (m.source != source_) lock_.release();
    source_ = m.source;
    (void)lock_.obey(from, now);
  }
  /// The plant selection changed: the next accepted sample's writer is locked afresh.
  void release() noexcept { lock_.release(); }
  /// Samples refused from a second writer of the followed source.
  [[nodiscard]] std::uint64_t refused() const noexcept { return refusals_.count(); }
  /// Samples refused for an out-of-range enumeration value.
  [[nodiscard]] std::uint64_t refused_invalid() const noexcept { return invalid_.count(); }
  [[nodiscard]] std::uint64_t writers() const noexcept { return lock_.writers(); }

 private:
  nodes::WriterLock lock_;
  StatusReporter& status_;
  std::uint32_t code_;
  signals::PlantSource source_ = signals::PlantSource::none;
  RefusalReport refusals_;
  RefusalReport invalid_;
  std::array<char, 128> text_{};  // the event's text, formatted without allocating
};

}  // namespace hdrive::service
