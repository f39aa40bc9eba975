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

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/status.h"
#include "hdrive/transport/topics.h"

namespace hdrive::transport {

namespace detail {

namespace fast {
class Reader;
}

class ReaderCore {
 public:
  static constexpr std::size_t kMaxBatch = 64;  // samples per take() call at most

  ReaderCore(Participant& participant, std::size_t topic_index, std::size_t sample_size);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes up to `capacity` (<= kMaxBatch) samples into `out` (contiguous, sample_size apart);
  /// returns the number of valid samples stored there, or -1 on error.
  long take(void* out, std::size_t capacity) noexcept;
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept;

  bool shm_in_use() const noexcept { return shm_; }
  ReaderStatus status() const noexcept { return counters_.snapshot(); }
  bool wait_for_match(std::int32_t writers, std::chrono::nanoseconds timeout) const noexcept;
  ReaderCounters& counters() noexcept { return counters_; }
  bool last_take_was_zero_copy() const;

 private:
  struct Buffers;
  EntityHandle reader_ = 0;
  EntityHandle waitset_ = 0;
  std::size_t sample_size_;
  bool shm_ = false;
  std::unique_ptr<Buffers> buffers_;  // pointer and sample-info arrays, sized at construction
  ReaderCounters counters_;
  std::unique_ptr<fast::Reader> fast_;  // Fast DDS backend; null on Cyclone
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
    const long n = core_->take(out.data(), out.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  /// Waits until a sample (or an instance-state change) is available, at most `timeout`.
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept { return core_->wait_for_data(timeout); }

  bool shm_in_use() const noexcept { return core_->shm_in_use(); }
  /// Diagnostic, not for the hot path (reads /proc/self/maps): true when the last take() read its
  /// first sample in place from a shared-memory segment, i.e. Fast DDS data-sharing delivered a
  /// plain type zero-copy. Always false on Cyclone (dds_take copies out of the iceoryx chunk).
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
