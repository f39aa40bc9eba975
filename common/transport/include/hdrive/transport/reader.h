#pragma once
// Reader<T>: typed reader of topic Topic<T>.
//
//   Reader<hdrive_msg_MeasuredState> r(participant);
//   std::array<hdrive_msg_MeasuredState, 4> buf;
//   if (r.wait_for_data(5ms) == WaitResult::data) { std::size_t n = r.take(buf); ... }
//
// take() copies into caller-provided storage (no allocation, no loans to return) and returns only
// valid samples, oldest first. wait_for_data() blocks on a waitset with a timeout, so a loop
// notices missing samples itself. Single-threaded: one thread uses a given reader.
// Fast-path topics with SHM on: samples from writers on this host's iceoryx come through an
// iceoryx subscriber whose WaitSet the loop sleeps on; samples from other writers (remote hosts,
// non-hdrive tools) through DDS, whose listener wakes the same WaitSet. DDS copies of samples
// that already came over iceoryx are dropped (their writer announces our iceoryx token).
// The in-memory backend (dds: memory) copies samples from writers of this process only.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/status.h"
#include "hdrive/transport/topics.h"

namespace hdrive::transport {

namespace detail {

class ReaderBackend;

/// The vendor-free part of a reader: the batch limit and the status counters; everything else
/// goes to the ReaderBackend chosen at construction (src/backend.h: the participant's backend,
/// or the iceoryx fast-path composition).
class ReaderCore {
 public:
  static constexpr std::size_t kMaxBatch = 64;  // samples per take() call at most

  ReaderCore(Participant& participant, std::size_t topic_index, std::size_t sample_size);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes up to `capacity` (<= kMaxBatch) samples into `out` (contiguous, sample_size apart),
  /// and each one's writer into `from` when not null; returns the number of valid samples
  /// stored there, or -1 on error.
  long take(void* out, WriterId* from, std::size_t capacity) noexcept;
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept;

  bool shm_in_use() const noexcept;
  ReaderStatus status() const noexcept { return counters_.snapshot(); }
  bool wait_for_match(std::int32_t writers, std::chrono::nanoseconds timeout) const noexcept;
  bool last_take_was_zero_copy() const;

 private:
  ReaderCounters counters_;                 // declared before backend_: its listeners write here
  std::unique_ptr<ReaderBackend> backend_;
};

}  // namespace detail

template <class T>
class Reader {
 public:
  explicit Reader(Participant& participant)
      : core_(std::make_unique<detail::ReaderCore>(participant, Topic<T>::index, sizeof(T))) {}

  const TopicInfo& topic() const noexcept { return topic_info<T>(); }

  /// Takes up to min(out.size(), kMaxBatch) samples; returns how many valid ones were stored.
  /// A middleware error returns 0 and counts nothing (use status()).
  std::size_t take(std::span<T> out) noexcept {
    const long n = core_->take(out.data(), nullptr, out.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  /// As take(), and from[i] tells which writer sent out[i] (from.size() >= out.size()).
  std::size_t take(std::span<T> out, std::span<WriterId> from) noexcept {
    const std::size_t capacity = from.size() < out.size() ? from.size() : out.size();
    const long n = core_->take(out.data(), from.data(), capacity);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  /// Waits until a sample (or an instance-state change) is available, at most `timeout`.
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept { return core_->wait_for_data(timeout); }

  bool shm_in_use() const noexcept { return core_->shm_in_use(); }
  /// Diagnostic, not for the hot path (reads /proc/self/maps): true when the last take() read its
  /// first sample in place from a shared-memory segment, i.e. Fast DDS data-sharing delivered a
  /// plain type zero-copy. False on Cyclone and on the iceoryx fast path (take copies the chunk
  /// out and returns it at once).
  bool last_take_was_zero_copy() const { return core_->last_take_was_zero_copy(); }
  ReaderStatus status() const noexcept { return core_->status(); }
  /// Start-up helper: waits (polling) until `writers` writers are matched; false on timeout.
  bool wait_for_match(std::int32_t writers, std::chrono::nanoseconds timeout) const noexcept {
    return core_->wait_for_match(writers, timeout);
  }

 private:
  std::unique_ptr<detail::ReaderCore> core_;
};

}  // namespace hdrive::transport
