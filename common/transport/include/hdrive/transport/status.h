#pragma once
// Communication status of readers and writers: counters updated by middleware listeners into
// atomics, read without blocking (snapshots). Use them to report "peer lost" and "no match".

#include <atomic>
#include <chrono>
#include <cstdint>

namespace hdrive::transport {

enum class WaitResult : std::uint8_t { data, timeout, error };
enum class WriteResult : std::uint8_t { ok, error };

/// Which writer sent a sample, as this reader's transport tells writers apart: the iceoryx
/// publisher port, the DDS publication (its GUID on Fast DDS, its instance handle on Cyclone) or
/// the in-memory writer port. One writer keeps one id for its life and two writers never share
/// one, so a plant source can obey a single servo (nodes/command_gate.h). It is not proof of
/// who the writer is: only DDS Security authenticates writers.
struct WriterId {
  enum class Path : std::uint8_t { none, iceoryx, dds, memory };
  Path path = Path::none;
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
  bool operator==(const WriterId&) const = default;
  [[nodiscard]] bool known() const noexcept { return path != Path::none; }
};

struct ReaderStatus {
  std::int32_t matched_writers = 0;      ///< writers currently matched
  std::int32_t alive_writers = 0;        ///< matched writers whose liveliness is asserted
  std::int32_t not_alive_writers = 0;    ///< matched writers whose lease expired
  std::uint64_t liveliness_lost = 0;     ///< cumulative alive -> not-alive transitions
  std::uint64_t deadline_missed = 0;     ///< cumulative requested-deadline misses
  std::uint64_t incompatible_qos = 0;    ///< cumulative writers refused for incompatible QoS
  std::uint64_t samples_lost = 0;        ///< cumulative samples known lost
  std::uint64_t iox_samples = 0;         ///< samples taken from the iceoryx fast path
  std::uint64_t dds_samples = 0;         ///< samples taken from DDS (remote or non-iceoryx writers)
  std::uint64_t dds_local_dropped = 0;   ///< DDS copies of samples that came over iceoryx, dropped
  /// A writer was matched once and none is alive now.
  bool peer_lost() const noexcept { return liveliness_lost > 0 && alive_writers == 0; }
};

struct WriterStatus {
  std::int32_t matched_readers = 0;
  std::uint64_t deadline_missed = 0;     ///< cumulative offered-deadline misses
  std::uint64_t incompatible_qos = 0;
  std::uint64_t liveliness_lost = 0;
  std::int32_t network_readers = 0;      ///< matched readers not on this host's iceoryx (get DDS)
  std::uint64_t iox_samples = 0;         ///< samples published over the iceoryx fast path
  std::uint64_t dds_samples = 0;         ///< samples written to DDS
  std::int32_t loans_outstanding = 0;    ///< loans taken and neither published nor released
};

namespace detail {

/// Listener-side storage; one per reader, written by middleware threads.
struct ReaderCounters {
  std::atomic<std::int32_t> matched{0};
  std::atomic<std::int32_t> alive{0};
  std::atomic<std::int32_t> not_alive{0};
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> samples_lost{0};
  std::atomic<std::uint64_t> iox_samples{0};
  std::atomic<std::uint64_t> dds_samples{0};
  std::atomic<std::uint64_t> dds_local_dropped{0};
  ReaderStatus snapshot() const noexcept;
};

struct WriterCounters {
  std::atomic<std::int32_t> matched{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::atomic<std::int32_t> network_readers{0};
  std::atomic<std::uint64_t> iox_samples{0};
  std::atomic<std::uint64_t> dds_samples{0};
  WriterStatus snapshot() const noexcept;
};

/// Adds n to a counter that only its owner thread writes (no read-modify-write needed).
template <class V>
inline void bump(std::atomic<V>& counter, V n = 1) noexcept {
  counter.store(counter.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

/// Start-up helper: polls `count` until it reaches `target`; false after `timeout`.
bool wait_for_count(const std::atomic<std::int32_t>& count, std::int32_t target, std::chrono::nanoseconds timeout) noexcept;

}  // namespace detail
}  // namespace hdrive::transport
