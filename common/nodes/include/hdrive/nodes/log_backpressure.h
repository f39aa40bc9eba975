// Lockstep back-pressure from the logger to the plant source (hdrive/logger_progress).
// Over shared memory a reader sends no acknowledgement, and a KEEP_LAST writer never waits for
// one, so a lockstep graph running flat out can outrun a logger whose CPU or disk lags, and the
// log loses rows. The logger reports how far it has recorded (ProgressReporter); the plant source
// holds sample k until every sample below k - window is recorded (LogBackpressure). The window
// must stay inside the shortest history a lost sample can be repaired from: the writers' own
// (fast_path_depth, 8 by default) when a path goes over UDP. Pure logic: messages and time come
// from the caller.
#pragma once

#include <cstdint>
#include <optional>

#include "hdrive/signals/messages.h"

namespace hdrive::nodes {

/// Logger side: what to publish on hdrive/logger_progress, and when.
class ProgressReporter {
 public:
  /// Publishes on an advance of at least `step` samples, on any advance once the logger is idle
  /// (it has taken everything: a waiting plant source is released at once, whatever its window),
  /// on a change of queue_ok, and at least every `period` [s]. Throws std::invalid_argument for
  /// step 0 or period <= 0.
  explicit ProgressReporter(std::uint64_t step = 16, double period = 0.1);

  /// After a drain at time `now` [s]: `taken` is the newest measured seq taken (none before the
  /// first), `queue_ok` whether the file writer keeps up, `idle` whether the drain found nothing
  /// new. While the writer lags, the reported progress is held where it was. Returns the message
  /// to publish now, if any.
  [[nodiscard]] std::optional<signals::LoggerProgress> update(std::optional<std::uint64_t> taken, bool queue_ok,
                                                              bool idle, double now) noexcept;

 private:
  std::uint64_t step_;
  double period_;
  signals::LoggerProgress last_{};
  bool published_ = false;
  double published_at_ = 0.0;
};

/// Plant-source side: whether the next sample may go out.
class LogBackpressure {
 public:
  /// `window` > 0 samples (throws std::invalid_argument otherwise).
  explicit LogBackpressure(std::uint64_t window);

  void on_progress(const signals::LoggerProgress& p) noexcept;
  /// True when sample `seq` is less than `window` ahead of what the logger has recorded.
  [[nodiscard]] bool may_publish(std::uint64_t seq) const noexcept;
  /// Samples below this seq are recorded (0 before any progress).
  [[nodiscard]] std::uint64_t recorded_until() const noexcept { return recorded_until_; }

 private:
  std::uint64_t window_;
  std::uint64_t recorded_until_ = 0;
};

}  // namespace hdrive::nodes
