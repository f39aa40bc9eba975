// WriterCore: the loan limit and zero-filled loans in front of the writer's backend (writer.h);
// the fast-path gate picks the iceoryx composition, otherwise the participant's backend writes.

#include "hdrive/transport/writer.h"

#include <cstring>

#include "backend.h"
#include "iox_fast_path.h"

namespace hdrive::transport::detail {

namespace {

std::unique_ptr<WriterBackend> make_backend(Participant& p, const WriterSpec& spec) {
  if (uses_iox_fast_path(p, spec.topic_index)) return std::make_unique<IoxFastPathWriter>(p, spec);
  return p.backend().make_writer(spec);
}

}  // namespace

WriterCore::WriterCore(Participant& participant, std::size_t topic_index, std::size_t sample_size)
    : sample_size_(sample_size), backend_(make_backend(participant, {topic_index, sample_size, counters_, {}})) {}

WriterCore::~WriterCore() = default;

void* WriterCore::loan() noexcept {
  if (outstanding_ >= static_cast<int>(kMaxLoans)) return nullptr;
  void* sample = backend_->loan();
  if (sample == nullptr) return nullptr;
  std::memset(sample, 0, sample_size_);  // every backend's loan starts as a zero sample
  ++outstanding_;
  return sample;
}

WriteResult WriterCore::publish(void* sample) noexcept {
  --outstanding_;
  return backend_->publish(sample);
}

void WriterCore::release(void* sample) noexcept {
  backend_->release(sample);
  --outstanding_;
}

WriteResult WriterCore::write(const void* sample) noexcept { return backend_->write(sample); }

bool WriterCore::shm_in_use() const noexcept { return backend_->shm_in_use(); }

bool WriterCore::loans_in_use() const noexcept { return backend_->loans_in_use(); }

bool WriterCore::wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept {
  return wait_for_count(counters_.matched, readers, timeout);
}

}  // namespace hdrive::transport::detail
