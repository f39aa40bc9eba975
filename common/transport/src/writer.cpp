// WriterCore: Cyclone writer with SHM loans or a fixed fallback pool (see writer.h).

#include "hdrive/transport/writer.h"

#include <cstring>

#include "cyclone_detail.h"
#include "fast_detail.h"

namespace hdrive::transport::detail {

namespace {

// Listener callbacks run on Cyclone threads; they only store into atomics.
void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  static_cast<WriterCounters*>(arg)->matched.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
}
void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
  static_cast<WriterCounters*>(arg)->deadline_missed.store(s.total_count, std::memory_order_relaxed);
}
void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
  static_cast<WriterCounters*>(arg)->incompatible_qos.store(s.total_count, std::memory_order_relaxed);
}
void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
  static_cast<WriterCounters*>(arg)->liveliness_lost.store(s.total_count, std::memory_order_relaxed);
}

}  // namespace

WriterCore::WriterCore(Participant& participant, std::size_t topic_index, std::size_t sample_size)
    : sample_size_(sample_size) {
  if (participant.fast_state() != nullptr) {
    fast_ = std::make_unique<fast::Writer>(participant, topic_index, counters_);
    shm_ = fast_->shm_in_use();
    loans_ = fast_->loans_in_use();
    slot_stride_ = (sample_size_ + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    fallback_ = std::make_unique<std::max_align_t[]>(slot_stride_ * kMaxLoans);
    return;
  }
  const EntityHandle topic = participant.topic(topic_index);
  dds_qos_t* q = make_qos(kTopics[topic_index].profile, participant.config().qos);
  dds_listener_t* l = dds_create_listener(&counters_);
  dds_lset_publication_matched(l, on_publication_matched);
  dds_lset_offered_deadline_missed(l, on_offered_deadline_missed);
  dds_lset_offered_incompatible_qos(l, on_offered_incompatible_qos);
  dds_lset_liveliness_lost(l, on_liveliness_lost);
  writer_ = dds_create_writer(participant.publisher(), topic, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  if (writer_ < 0) throw TransportError(dds_error(("creating writer for " + std::string(kTopics[topic_index].name)).c_str(), writer_));
  // Cyclone does not call listeners for status changes during dds_create_writer (a remote reader
  // already known is matched, or refused, inside it): seed the counters from the statuses.
  dds_publication_matched_status_t pm{};
  dds_offered_incompatible_qos_status_t iq{};
  if (dds_get_publication_matched_status(writer_, &pm) == DDS_RETCODE_OK) seed(counters_.matched, static_cast<std::int32_t>(pm.current_count));
  if (dds_get_offered_incompatible_qos_status(writer_, &iq) == DDS_RETCODE_OK) seed(counters_.incompatible_qos, std::uint64_t{iq.total_count});
  shm_ = dds_is_shared_memory_available(writer_);
  zero_copy_ = dds_is_loan_available(writer_);
  loans_ = zero_copy_;
  if (!zero_copy_) {
    slot_stride_ = (sample_size_ + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    fallback_ = std::make_unique<std::max_align_t[]>(slot_stride_ * kMaxLoans);
  }
}

WriterCore::~WriterCore() {
  if (!fast_) dds_delete(writer_);
}

bool WriterCore::is_fallback(const void* sample, std::size_t* slot) const noexcept {
  if (!fallback_) return false;
  for (std::size_t i = 0; i < kMaxLoans; ++i) {
    if (sample == &fallback_[i * slot_stride_]) {
      *slot = i;
      return true;
    }
  }
  return false;
}

void* WriterCore::loan() noexcept {
  if (outstanding_ >= static_cast<int>(kMaxLoans)) return nullptr;
  void* sample = nullptr;
  if (zero_copy_) {
    if (dds_loan_sample(writer_, &sample) != DDS_RETCODE_OK || sample == nullptr) return nullptr;
  } else {
    for (std::size_t i = 0; i < kMaxLoans; ++i) {
      if ((fallback_used_ & (1u << i)) == 0) {
        fallback_used_ |= 1u << i;
        sample = &fallback_[i * slot_stride_];
        break;
      }
    }
    if (sample == nullptr) return nullptr;
  }
  std::memset(sample, 0, sample_size_);
  ++outstanding_;
  return sample;
}

WriteResult WriterCore::publish(void* sample) noexcept {
  std::size_t slot = 0;
  WriteResult r = WriteResult::error;
  if (fast_) r = fast_->write(sample);
  else r = dds_write(writer_, sample) == DDS_RETCODE_OK ? WriteResult::ok : WriteResult::error;  // a chunk is consumed, even on error
  if (is_fallback(sample, &slot)) fallback_used_ &= ~(1u << slot);
  --outstanding_;
  return r;
}

void WriterCore::release(void* sample) noexcept {
  std::size_t slot = 0;
  if (is_fallback(sample, &slot)) {
    fallback_used_ &= ~(1u << slot);
  } else {
    dds_return_loan(writer_, &sample, 1);
  }
  --outstanding_;
}

WriteResult WriterCore::write(const void* sample) noexcept {
  if (fast_) return fast_->write(sample);
  return dds_write(writer_, sample) == DDS_RETCODE_OK ? WriteResult::ok : WriteResult::error;
}

bool WriterCore::wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept {
  return wait_for_count(counters_.matched, readers, timeout);
}

}  // namespace hdrive::transport::detail
