#pragma once
// The iceoryx fast path as a composition (docs/transport.md, "Fast path (iceoryx)"): a fast-path
// endpoint of a participant with shared memory is raw iceoryx for the processes on this host
// (iox_path.h) plus a DDS endpoint of the participant's backend for everyone else (remote
// hosts, third-party tools), sharing one set of counters. The gate is uses_iox_fast_path().
//
// Writer: publish() delivers the chunk over iceoryx, then writes a DDS copy only while a matched
// reader is not on our iceoryx (WriterCounters::network_readers, kept by the DDS side).
// Reader: the loop sleeps on the iceoryx WaitSet; the DDS side wakes it for samples from other
// writers and drops the copies of samples that came over iceoryx (writers with our token).

#include <atomic>
#include <cstddef>
#include <memory>

#include "backend.h"
#include "iox_path.h"

namespace hdrive::transport {
class Participant;
}

namespace hdrive::transport::detail {

/// True when kTopics[topic_index] goes through the iceoryx fast path on this participant:
/// shared memory is enabled and the topic has the fast_path profile.
bool uses_iox_fast_path(const Participant& participant, std::size_t topic_index) noexcept;

class IoxFastPathWriter final : public WriterBackend {
 public:
  /// `spec.iox_token` is ignored: the participant's token is announced by the DDS side.
  IoxFastPathWriter(Participant& participant, const WriterSpec& spec);

  void* loan() noexcept override { return iox_.loan(); }
  WriteResult publish(void* chunk) noexcept override;
  void release(void* chunk) noexcept override { iox_.release(chunk); }
  WriteResult write(const void* sample) noexcept override;
  bool shm_in_use() const noexcept override { return true; }
  bool loans_in_use() const noexcept override { return true; }

 private:
  std::size_t sample_size_;
  WriterCounters& counters_;
  iox_path::Publisher iox_;
  std::unique_ptr<std::max_align_t[]> copy_;  // the sample kept for DDS after iceoryx took the chunk
  std::unique_ptr<WriterBackend> dds_;         // destroyed first: its listeners use the counters
};

class IoxFastPathReader final : public ReaderBackend, private DataNotifier {
 public:
  IoxFastPathReader(Participant& participant, const ReaderSpec& spec);

  long take(unsigned char* out, WriterId* from, std::size_t n) noexcept override;
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept override;
  bool shm_in_use() const noexcept override { return true; }
  bool last_take_was_zero_copy() const override { return dds_->last_take_was_zero_copy(); }

 private:
  /// The DDS side has samples (any middleware thread): wake the loop's WaitSet.
  void on_dds_data() noexcept override;

  std::size_t sample_size_;
  ReaderCounters& counters_;
  iox_path::Subscriber iox_;
  std::atomic<bool> dds_pending_{true};  // DDS may hold samples (true at first: it may already)
  std::unique_ptr<ReaderBackend> dds_;   // destroyed first: its listener wakes iox_
};

}  // namespace hdrive::transport::detail
