#pragma once
// Writer<T>: typed writer of topic Topic<T>, with zero-copy loans.
//
//   Writer<hdrive_msg_MeasuredState> w(participant);
//   if (auto loan = w.loan()) { loan->seq = n; ...; w.publish(std::move(loan)); }
//
// Fast-path topics with SHM on: loan() hands out an iceoryx chunk and publish() delivers it to
// every reader on this host's iceoryx (zero-copy, the reader's WaitSet is woken directly); the
// sample is also written to DDS, by copy, only while a matched reader is not on our iceoryx
// (another host, a third-party tool): status().network_readers. Every other case: loan() lends a
// slot of writer-owned storage that publish() writes through DDS (Fast DDS converts it field by
// field into its own sample). At most kMaxLoans loans are outstanding per writer; a Loan not
// published returns itself when destroyed.
// Hot path (loan, publish, write, status) allocates nothing in this layer and never throws.
// Single-threaded: one thread uses a given writer.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/status.h"
#include "hdrive/transport/topics.h"

namespace hdrive::transport {

namespace detail {

namespace fast {
class Writer;
}
namespace iox_path {
class Publisher;
}
class MatchMonitor;

class WriterCore {
 public:
  static constexpr std::size_t kMaxLoans = 8;  // Cyclone 0.10: max outstanding loans per writer

  WriterCore(Participant& participant, std::size_t topic_index, std::size_t sample_size);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  /// A sample buffer to fill, or nullptr when kMaxLoans are outstanding or SHM refused a chunk.
  void* loan() noexcept;
  /// Writes a loaned buffer and ends the loan (also on error).
  WriteResult publish(void* sample) noexcept;
  /// Ends a loan without writing.
  void release(void* sample) noexcept;
  WriteResult write(const void* sample) noexcept;

  bool shm_in_use() const noexcept { return shm_; }
  bool loans_in_use() const noexcept { return loans_; }
  WriterStatus status() const noexcept { return counters_.snapshot(); }
  bool wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept;
  WriterCounters& counters() noexcept { return counters_; }
  /// Our iceoryx domain's token ("" without the iceoryx fast path), see Participant::iox_token.
  const std::string& iox_token() const noexcept { return iox_token_; }
  /// Cyclone: asks which matched readers are off our iceoryx (MatchMonitor's thread, never the loop).
  void recount_network_readers() noexcept;
  /// Cyclone: the participant's monitor, poked by this writer's match listener (null without iceoryx).
  MatchMonitor* match_monitor() const noexcept { return monitor_; }

 private:
  bool is_fallback(const void* sample, std::size_t* slot) const noexcept;
  WriteResult write_dds(const void* sample) noexcept;

  EntityHandle writer_ = 0;
  std::size_t sample_size_;
  bool shm_ = false;
  bool zero_copy_ = false;  // Cyclone: loan() lends iceoryx chunks
  bool loans_ = false;      // zero-copy loans: iceoryx chunks (Cyclone) or DataWriter loans (Fast DDS)
  int outstanding_ = 0;
  std::unique_ptr<std::max_align_t[]> fallback_;  // kMaxLoans slots when loans are unavailable
  std::size_t slot_stride_ = 0;                    // in max_align_t units
  std::uint32_t fallback_used_ = 0;                // bit i: slot i is lent out
  WriterCounters counters_;
  std::unique_ptr<fast::Writer> fast_;  // Fast DDS backend; null on Cyclone
  std::unique_ptr<iox_path::Publisher> iox_;   // iceoryx fast path; null when not used
  std::unique_ptr<std::max_align_t[]> copy_;   // the sample kept for DDS after iox took the chunk
  std::string iox_token_;
  MatchMonitor* monitor_ = nullptr;
};

}  // namespace detail

/// A sample lent by Writer<T>::loan(); empty (false) when no buffer was available.
template <class T>
class Loan {
 public:
  Loan() = default;
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;
  Loan(Loan&& o) noexcept : core_(std::exchange(o.core_, nullptr)), sample_(std::exchange(o.sample_, nullptr)) {}
  Loan& operator=(Loan&& o) noexcept {
    if (this != &o) {
      reset();
      core_ = std::exchange(o.core_, nullptr);
      sample_ = std::exchange(o.sample_, nullptr);
    }
    return *this;
  }
  ~Loan() { reset(); }

  explicit operator bool() const noexcept { return sample_ != nullptr; }
  T& operator*() const noexcept { return *sample_; }
  T* operator->() const noexcept { return sample_; }
  T* get() const noexcept { return sample_; }

  /// Returns the buffer unwritten.
  void reset() noexcept {
    if (sample_ != nullptr) core_->release(sample_);
    core_ = nullptr;
    sample_ = nullptr;
  }

 private:
  template <class U>
  friend class Writer;
  Loan(detail::WriterCore* core, T* sample) noexcept : core_(core), sample_(sample) {}
  T* release_for_publish() noexcept {
    core_ = nullptr;
    return std::exchange(sample_, nullptr);
  }

  detail::WriterCore* core_ = nullptr;
  T* sample_ = nullptr;
};

template <class T>
class Writer {
 public:
  explicit Writer(Participant& participant)
      : core_(std::make_unique<detail::WriterCore>(participant, Topic<T>::index, sizeof(T))) {}

  const TopicInfo& topic() const noexcept { return topic_info<T>(); }

  /// A zero-initialized sample to fill (zero-copy when loans_in_use()); empty if none is free.
  Loan<T> loan() noexcept { return Loan<T>(core_.get(), static_cast<T*>(core_->loan())); }
  /// Publishes a filled loan; an empty loan gives error.
  WriteResult publish(Loan<T>&& loan) noexcept {
    if (!loan) return WriteResult::error;
    return core_->publish(loan.release_for_publish());
  }
  /// Copying write (the sample is serialized or copied into a chunk by the middleware).
  WriteResult write(const T& sample) noexcept { return core_->write(&sample); }

  bool shm_in_use() const noexcept { return core_->shm_in_use(); }
  bool loans_in_use() const noexcept { return core_->loans_in_use(); }
  WriterStatus status() const noexcept { return core_->status(); }
  /// Start-up helper: waits (polling) until `readers` readers are matched; false on timeout.
  bool wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept {
    return core_->wait_for_match(readers, timeout);
  }

 private:
  std::unique_ptr<detail::WriterCore> core_;
};

}  // namespace hdrive::transport
