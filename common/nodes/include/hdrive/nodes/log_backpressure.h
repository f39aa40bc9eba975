// Lockstep back-pressure from the recorders (the logger, hdrive-telemetry) to the plant source
// (hdrive/logger_progress). Over shared memory a reader sends no acknowledgement, and a KEEP_LAST
// writer never waits for one, so a lockstep graph running flat out can outrun a recorder whose
// CPU or disk lags, and it loses samples. Each recorder reports how far it has taken
// (ProgressReporter); the plant source holds sample k until every recorder has taken every sample
// below k - window (LogBackpressure). The window must stay inside the shortest history a lost
// sample can be repaired from: the writers' own when a path goes over UDP, the reader's queue
// over iceoryx (service::lockstep_log_window). Pure logic: messages and time come from the caller.
#pragma once

#include <array>
#include <cstddef>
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
  static constexpr std::size_t kMaxReporters = 4;

  /// `window` > 0 samples; `reporters` in 1..kMaxReporters recorders must each report before
  /// anything counts as recorded (throws std::invalid_argument otherwise).
  explicit LogBackpressure(std::uint64_t window, std::size_t reporters = 1);

  /// Progress from the recorder `reporter` (any key that tells recorders apart: the writer's id).
  /// A key beyond kMaxReporters distinct ones is ignored.
  void on_progress(const signals::LoggerProgress& p, std::uint64_t reporter = 0) noexcept;
  /// True when sample `seq` is less than `window` ahead of what every recorder has taken.
  [[nodiscard]] bool may_publish(std::uint64_t seq) const noexcept;
  /// Samples below this seq are taken by every recorder (0 until each has reported).
  [[nodiscard]] std::uint64_t recorded_until() const noexcept { return recorded_until_; }

 private:
  struct Reporter {
    std::uint64_t key = 0;
    std::uint64_t until = 0;
  };
  std::uint64_t window_;
  std::size_t expected_;
  std::array<Reporter, kMaxReporters> reporters_{};
  std::size_t known_ = 0;
  std::uint64_t recorded_until_ = 0;
};

}  // namespace hdrive::nodes
