// WriterLock: obey one writer of a topic (docs/safety.md "Who may command the plant"). Without
// DDS Security any participant on the domain can write any hdrive topic; a reader whose input
// drives currents (the plant source's commands, the servo's measured state and set-points, the
// supervisor's measured state) follows a single writer:
//   - the caller checks a sample's content first and calls obey() for a valid one: an unlocked
//     lock takes that writer;
//   - foreign(from, now) tells whether a sample comes from another writer than the locked one,
//     and tracks runs of such samples: samples less than `foreign_gap` apart spanning
//     `foreign_trip` trip the lock (the reader then holds its outputs safe until reset());
//   - the lock lapses when the locked writer has been silent for `lapse` (it died and was
//     restarted, or a swap handed the topic to another source: the reader's own timeout has made
//     it safe by then), and release() drops it at once (a new plant selection).
// Pure logic, no allocation or exceptions after construction; time comes from the caller.
#pragma once

#include <cstdint>

namespace hdrive::nodes {

/// Who sent a sample, as the transport tells writers apart (service::sender_of converts a
/// transport::WriterId); opaque here.
struct SenderId {
  std::uint64_t path = 0;
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
  bool operator==(const SenderId&) const = default;
};

struct WriterLockConfig {
  double lapse = 5e-3;          ///< [s] locked writer silent this long: another may take its place; > 0
  double foreign_trip = 0.05;   ///< [s] a run of foreign samples this long trips; > 0
  double foreign_gap = 0.25;    ///< [s] foreign samples closer than this form one run; > 0
};

class WriterLock {
 public:
  /// Throws std::invalid_argument for an invalid configuration.
  explicit WriterLock(const WriterLockConfig& config);

  /// True when `from` is not the locked writer at time `now` [s] (counted towards a trip).
  /// Unlocked (or lapsed): false, anyone may be checked and obeyed.
  bool foreign(const SenderId& from, double now) noexcept;
  /// A valid sample of `from` (not foreign) at `now`: an unlocked lock takes `from`. Returns true
  /// when this is another writer than the one obeyed before (the first lock included).
  bool obey(const SenderId& from, double now) noexcept;

  void release() noexcept { locked_ = false; }
  /// Clears a trip and the lock.
  void reset() noexcept;

  [[nodiscard]] bool tripped() const noexcept { return tripped_; }
  [[nodiscard]] bool locked() const noexcept { return locked_; }
  [[nodiscard]] const SenderId& obeyed() const noexcept { return obeyed_; }
  /// How many writers were obeyed in turn (the same writer locked again after a lapse is not
  /// counted again).
  [[nodiscard]] std::uint64_t writers() const noexcept { return writers_; }

 private:
  WriterLockConfig config_;
  bool locked_ = false;
  bool tripped_ = false;
  SenderId obeyed_{};
  double last_obeyed_ = 0.0;
  bool run_ = false;
  double run_since_ = 0.0;
  double run_last_ = 0.0;
  std::uint64_t writers_ = 0;
};

}  // namespace hdrive::nodes
