#pragma once
// Writer<T>: typed writer of topic Topic<T>, with zero-copy loans.
//
//   Writer<hdrive_msg_MeasuredState> w(participant);
//   if (auto loan = w.loan()) { loan->seq = n; ...; w.publish(std::move(loan)); }
//
// Fast-path topics with SHM on: loan() hands out an iceoryx chunk and publish() delivers it to
// every reader on this host's iceoryx (zero-copy, the reader's WaitSet is woken directly); the
// sample is also written to DDS, by copy, only while a matched reader is not on our iceoryx
// (another host, a third-party tool): status().network_readers. Without the fast path, loan()
// lends a slot of a writer-owned pool that publish() writes through DDS (Fast DDS converts it
// field by field into its own sample). At most kMaxLoans loans are outstanding per writer; a Loan not
// published returns itself when destroyed.
// The in-memory backend (dds: memory) lends a pool slot whose publish() copies it into the
// histories of the readers in this process.
// Hot path (loan, publish, write, status) allocates nothing in this layer and never throws.
// Single-threaded: one thread uses a given writer.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/status.h"
#include "hdrive/transport/topics.h"

namespace hdrive::transport {

namespace detail {

class WriterBackend;

/// The vendor-free part of a writer: the loan limit, zero-filled loans and the status counters;
/// everything else goes to the WriterBackend chosen at construction (src/backend.h: the
/// participant's backend, or the iceoryx fast-path composition).
class WriterCore {
 public:
  static constexpr std::size_t kMaxLoans = 8;  // iceoryx 2.0 and Cyclone 0.10: max outstanding loans per writer

  WriterCore(Participant& participant, std::size_t topic_index, std::size_t sample_size);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  /// A zero-filled sample buffer, or nullptr when kMaxLoans are outstanding or the backend has none.
  void* loan() noexcept;
  /// Writes a loaned buffer and ends the loan (also on error).
  WriteResult publish(void* sample) noexcept;
  /// Ends a loan without writing.
  void release(void* sample) noexcept;
  WriteResult write(const void* sample) noexcept;

  bool shm_in_use() const noexcept;
  bool loans_in_use() const noexcept;
  WriterStatus status() const noexcept {
    WriterStatus s = counters_.snapshot();
    s.loans_outstanding = outstanding_;
    return s;
  }
  bool wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept;

 private:
  std::size_t sample_size_;
  int outstanding_ = 0;
  WriterCounters counters_;                 // declared before backend_: its listeners write here
  std::unique_ptr<WriterBackend> backend_;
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
