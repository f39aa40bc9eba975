// The iceoryx fast path composed with a DDS endpoint for the outside view (iox_fast_path.h).

#include "iox_fast_path.h"

#include <cstring>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/topics.h"

namespace hdrive::transport::detail {

bool uses_iox_fast_path(const Participant& participant, std::size_t topic_index) noexcept {
  return participant.shm_enabled() && kTopics[topic_index].profile == QosProfile::fast_path;
}

IoxFastPathWriter::IoxFastPathWriter(Participant& participant, const WriterSpec& spec)
    : sample_size_(spec.sample_size),
      counters_(spec.counters),
      iox_(participant.config(), spec.topic_index, spec.sample_size),
      copy_(std::make_unique<std::max_align_t[]>((spec.sample_size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t))),
      dds_(participant.backend().make_writer({spec.topic_index, spec.sample_size, spec.counters, participant.iox_token()})) {}

WriteResult IoxFastPathWriter::publish(void* chunk) noexcept {
  // The chunk belongs to the readers once published: keep a copy for DDS first, only when a
  // reader off our iceoryx needs one (a local reader never pays for a remote one).
  const bool network = counters_.network_readers.load(std::memory_order_relaxed) > 0;
  if (network) std::memcpy(copy_.get(), chunk, sample_size_);
  iox_.publish(chunk);
  bump(counters_.iox_samples, std::uint64_t{1});
  return network ? dds_->write(copy_.get()) : WriteResult::ok;
}

WriteResult IoxFastPathWriter::write(const void* sample) noexcept {
  void* chunk = iox_.loan();
  if (chunk == nullptr) return WriteResult::error;
  std::memcpy(chunk, sample, sample_size_);
  return publish(chunk);
}

IoxFastPathReader::IoxFastPathReader(Participant& participant, const ReaderSpec& spec)
    : sample_size_(spec.sample_size),
      counters_(spec.counters),
      iox_(participant.config(), spec.topic_index, spec.sample_size, static_cast<std::size_t>(participant.config().qos.fast_path_depth)),
      dds_(participant.backend().make_reader({spec.topic_index, spec.sample_size, spec.counters, participant.iox_token(), this})) {}

void IoxFastPathReader::on_dds_data() noexcept {
  dds_pending_.store(true, std::memory_order_release);
  iox_.wake();
}

long IoxFastPathReader::take(unsigned char* out, WriterId* from, std::size_t n) noexcept {
  // iceoryx first: a writer delivers there before it writes the DDS copy, so a copy found below
  // belongs to a sample already taken (and is dropped by its writer's token).
  const std::size_t got = iox_.take(out, from, n);
  bump(counters_.iox_samples, std::uint64_t{got});
  if (got == n || !dds_pending_.exchange(false, std::memory_order_acq_rel)) return static_cast<long>(got);
  const long more = dds_->take(out + got * sample_size_, from != nullptr ? from + got : nullptr, n - got);
  if (more < 0) return got > 0 ? static_cast<long>(got) : -1;
  if (got + static_cast<std::size_t>(more) == n) dds_pending_.store(true, std::memory_order_release);  // may hold more
  return static_cast<long>(got) + more;
}

WaitResult IoxFastPathReader::wait_for_data(std::chrono::nanoseconds timeout) noexcept {
  if (dds_pending_.load(std::memory_order_acquire)) return WaitResult::data;
  return iox_.wait(timeout);
}

}  // namespace hdrive::transport::detail
