// ReaderCore: Cyclone reader, waitset with a read condition, listener-fed counters (reader.h).

#include "hdrive/transport/reader.h"

#include <array>
#include <cstring>

#include "cyclone_detail.h"
#include "fast_detail.h"

namespace hdrive::transport::detail {

struct ReaderCore::Buffers {
  std::array<void*, kMaxBatch> ptrs{};
  std::array<dds_sample_info_t, kMaxBatch> infos{};
};

namespace {

void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->alive.store(static_cast<std::int32_t>(s.alive_count), std::memory_order_relaxed);
  c->not_alive.store(static_cast<std::int32_t>(s.not_alive_count), std::memory_order_relaxed);
  if (s.not_alive_count_change > 0)
    c->liveliness_lost.fetch_add(static_cast<std::uint64_t>(s.not_alive_count_change), std::memory_order_relaxed);
}
void on_requested_deadline_missed(dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
  static_cast<ReaderCounters*>(arg)->deadline_missed.store(s.total_count, std::memory_order_relaxed);
}
void on_subscription_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
  static_cast<ReaderCounters*>(arg)->matched.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
}
void on_requested_incompatible_qos(dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* arg) {
  static_cast<ReaderCounters*>(arg)->incompatible_qos.store(s.total_count, std::memory_order_relaxed);
}
void on_sample_lost(dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
  static_cast<ReaderCounters*>(arg)->samples_lost.store(s.total_count, std::memory_order_relaxed);
}

}  // namespace

ReaderCore::ReaderCore(Participant& participant, std::size_t topic_index, std::size_t sample_size)
    : sample_size_(sample_size), buffers_(std::make_unique<Buffers>()) {
  if (participant.fast_state() != nullptr) {
    fast_ = std::make_unique<fast::Reader>(participant, topic_index, counters_);
    shm_ = fast_->shm_in_use();
    return;
  }
  const EntityHandle topic = participant.topic(topic_index);
  dds_qos_t* q = make_qos(kTopics[topic_index].profile, participant.config().qos);
  dds_listener_t* l = dds_create_listener(&counters_);
  dds_lset_liveliness_changed(l, on_liveliness_changed);
  dds_lset_requested_deadline_missed(l, on_requested_deadline_missed);
  dds_lset_subscription_matched(l, on_subscription_matched);
  dds_lset_requested_incompatible_qos(l, on_requested_incompatible_qos);
  dds_lset_sample_lost(l, on_sample_lost);
  reader_ = dds_create_reader(participant.subscriber(), topic, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  const std::string name(kTopics[topic_index].name);
  if (reader_ < 0) throw TransportError(dds_error(("creating reader for " + name).c_str(), reader_));
  // Cyclone does not call listeners for status changes during dds_create_reader: seed them.
  dds_subscription_matched_status_t sm{};
  dds_requested_incompatible_qos_status_t iq{};
  if (dds_get_subscription_matched_status(reader_, &sm) == DDS_RETCODE_OK) seed(counters_.matched, static_cast<std::int32_t>(sm.current_count));
  if (dds_get_requested_incompatible_qos_status(reader_, &iq) == DDS_RETCODE_OK) seed(counters_.incompatible_qos, std::uint64_t{iq.total_count});
  shm_ = dds_is_shared_memory_available(reader_);
  const dds_entity_t cond = dds_create_readcondition(reader_, DDS_ANY_STATE);
  waitset_ = dds_create_waitset(participant.participant());
  if (cond < 0 || waitset_ < 0 || dds_waitset_attach(waitset_, cond, reader_) != DDS_RETCODE_OK) {
    dds_delete(reader_);
    throw TransportError("creating the waitset for " + name + " failed");
  }
}

ReaderCore::~ReaderCore() {
  if (fast_) return;
  dds_delete(waitset_);
  dds_delete(reader_);  // also deletes its read condition
}

long ReaderCore::take(void* out, std::size_t capacity) noexcept {
  const std::size_t n = capacity < kMaxBatch ? capacity : kMaxBatch;
  if (n == 0) return 0;
  if (fast_) return fast_->take(out, n, sample_size_, counters_);
  // Take with loans and copy out: Cyclone 0.10.2 keeps the iceoryx chunk of a sample taken
  // into a caller's buffer, so after 256 samples an SHM reader stalls with
  // TOO_MANY_CHUNKS_HELD_IN_PARALLEL (cyclonedds#1409). Lent samples are returned right here.
  auto* base = static_cast<unsigned char*>(out);
  for (std::size_t i = 0; i < n; ++i) buffers_->ptrs[i] = nullptr;
  const dds_return_t got = dds_take(reader_, buffers_->ptrs.data(), buffers_->infos.data(), n, static_cast<std::uint32_t>(n));
  if (got < 0) return -1;
  // Keep the valid samples only, in order (invalid ones carry instance-state changes).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(got); ++i) {
    if (!buffers_->infos[i].valid_data) continue;
    std::memcpy(base + kept * sample_size_, buffers_->ptrs[i], sample_size_);
    ++kept;
  }
  if (got > 0) dds_return_loan(reader_, buffers_->ptrs.data(), got);
  return static_cast<long>(kept);
}

WaitResult ReaderCore::wait_for_data(std::chrono::nanoseconds timeout) noexcept {
  if (fast_) return fast_->wait_for_data(timeout);
  const dds_return_t rc = dds_waitset_wait(waitset_, nullptr, 0, to_duration(timeout));
  if (rc < 0) return WaitResult::error;
  return rc > 0 ? WaitResult::data : WaitResult::timeout;
}

bool ReaderCore::wait_for_match(std::int32_t writers, std::chrono::nanoseconds timeout) const noexcept {
  return wait_for_count(counters_.matched, writers, timeout);
}

}  // namespace hdrive::transport::detail

namespace hdrive::transport::detail {

bool ReaderCore::last_take_was_zero_copy() const {
  return fast_ && fast::in_shared_memory_segment(fast_->last_loan());
}

}  // namespace hdrive::transport::detail
