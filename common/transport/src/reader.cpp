// ReaderCore: the batch limit in front of the reader's backend (reader.h); the fast-path gate
// picks the iceoryx composition, otherwise the participant's backend reads.

#include "hdrive/transport/reader.h"

#include "backend.h"
#include "iox_fast_path.h"

namespace hdrive::transport::detail {

namespace {

std::unique_ptr<ReaderBackend> make_backend(Participant& p, const ReaderSpec& spec) {
  if (uses_iox_fast_path(p, spec.topic_index)) return std::make_unique<IoxFastPathReader>(p, spec);
  return p.backend().make_reader(spec);
}

}  // namespace

ReaderCore::ReaderCore(Participant& participant, std::size_t topic_index, std::size_t sample_size)
    : backend_(make_backend(participant, {topic_index, sample_size, counters_, {}, nullptr})) {}

ReaderCore::~ReaderCore() = default;

long ReaderCore::take(void* out, WriterId* from, std::size_t capacity) noexcept {
  const std::size_t n = capacity < kMaxBatch ? capacity : kMaxBatch;
  if (n == 0) return 0;
  return backend_->take(static_cast<unsigned char*>(out), from, n);
}

WaitResult ReaderCore::wait_for_data(std::chrono::nanoseconds timeout) noexcept { return backend_->wait_for_data(timeout); }

bool ReaderCore::shm_in_use() const noexcept { return backend_->shm_in_use(); }

bool ReaderCore::last_take_was_zero_copy() const { return backend_->last_take_was_zero_copy(); }

bool ReaderCore::wait_for_match(std::int32_t writers, std::chrono::nanoseconds timeout) const noexcept {
  return wait_for_count(counters_.matched, writers, timeout);
}

}  // namespace hdrive::transport::detail
