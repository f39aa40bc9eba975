// Cyclone reader: listener-fed counters, a waitset with a read condition when it is alone, loaned
// dds_take copied into the caller's buffers; as the outside view of an iceoryx subscriber it
// wakes that subscriber's WaitSet and drops the DDS copies of samples that came over iceoryx.

#include <array>
#include <cstring>

#include "cyclone_detail.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/reader.h"

namespace hdrive::transport::detail {

struct CycloneReader::Buffers {
  std::array<void*, ReaderCore::kMaxBatch> ptrs{};
  std::array<dds_sample_info_t, ReaderCore::kMaxBatch> infos{};
};

/// Cyclone publication handles seen by this reader and whether each writer is on our iceoryx.
/// Only the loop thread uses it; a writer is looked up once, at its first DDS sample.
struct CycloneReader::KnownWriters {
  static constexpr std::size_t kCapacity = 64;
  struct Entry {
    std::uint64_t handle = 0;
    bool local = false;
  };
  std::array<Entry, kCapacity> entries{};
  std::size_t size = 0;
  std::size_t next = 0;  // replaced round robin once full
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
void on_data_available(dds_entity_t, void* arg) { static_cast<DataNotifier*>(arg)->on_dds_data(); }

}  // namespace

CycloneReader::CycloneReader(CycloneParticipant& participant, const ReaderSpec& spec)
    : sample_size_(spec.sample_size), counters_(spec.counters), iox_token_(spec.iox_token), buffers_(std::make_unique<Buffers>()) {
  const dds_entity_t topic = participant.topic(spec.topic_index);
  dds_qos_t* q = make_qos(kTopics[spec.topic_index].profile, participant.config().qos);
  if (!iox_token_.empty()) dds_qset_userdata(q, iox_token_.data(), iox_token_.size());
  dds_listener_t* l = dds_create_listener(&counters_);
  if (spec.notify != nullptr) dds_lset_data_available_arg(l, on_data_available, spec.notify, false);
  dds_lset_liveliness_changed(l, on_liveliness_changed);
  dds_lset_requested_deadline_missed(l, on_requested_deadline_missed);
  dds_lset_subscription_matched(l, on_subscription_matched);
  dds_lset_requested_incompatible_qos(l, on_requested_incompatible_qos);
  dds_lset_sample_lost(l, on_sample_lost);
  reader_ = dds_create_reader(participant.subscriber(), topic, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  const std::string name(kTopics[spec.topic_index].name);
  if (reader_ < 0) throw TransportError(dds_error(("creating reader for " + name).c_str(), reader_));
  // Cyclone does not call listeners for status changes during dds_create_reader: seed them.
  dds_subscription_matched_status_t sm{};
  dds_requested_incompatible_qos_status_t iq{};
  if (dds_get_subscription_matched_status(reader_, &sm) == DDS_RETCODE_OK) seed(counters_.matched, static_cast<std::int32_t>(sm.current_count));
  if (dds_get_requested_incompatible_qos_status(reader_, &iq) == DDS_RETCODE_OK) seed(counters_.incompatible_qos, std::uint64_t{iq.total_count});
  if (!iox_token_.empty()) {
    known_ = std::make_unique<KnownWriters>();
    return;  // the loop sleeps on the iceoryx WaitSet; DDS wakes it through on_data_available
  }
  const dds_entity_t cond = dds_create_readcondition(reader_, DDS_ANY_STATE);
  waitset_ = dds_create_waitset(participant.participant());
  if (cond < 0 || waitset_ < 0 || dds_waitset_attach(waitset_, cond, reader_) != DDS_RETCODE_OK) {
    dds_delete(reader_);
    throw TransportError("creating the waitset for " + name + " failed");
  }
}

CycloneReader::~CycloneReader() {
  if (waitset_ > 0) dds_delete(waitset_);
  dds_delete(reader_);  // also deletes its read condition; no listener runs after this
}

bool CycloneReader::from_local_writer(std::uint64_t handle) noexcept {
  KnownWriters& k = *known_;
  for (std::size_t i = 0; i < k.size; ++i) {
    if (k.entries[i].handle == handle) return k.entries[i].local;
  }
  // First DDS sample of this writer: ask Cyclone once (allocates; not repeated per sample).
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, handle);
  const bool local = ep != nullptr && has_user_data(ep->qos, iox_token_);
  if (ep != nullptr) dds_builtintopic_free_endpoint(ep);
  const std::size_t slot = k.size < KnownWriters::kCapacity ? k.size++ : (k.next++ % KnownWriters::kCapacity);
  k.entries[slot] = {handle, local};
  return local;
}

long CycloneReader::take(unsigned char* base, WriterId* from, std::size_t n) noexcept {
  // Take with loans and copy out; lent samples are returned right here.
  for (std::size_t i = 0; i < n; ++i) buffers_->ptrs[i] = nullptr;
  const dds_return_t got = dds_take(reader_, buffers_->ptrs.data(), buffers_->infos.data(), n, static_cast<std::uint32_t>(n));
  if (got < 0) return -1;
  // Keep the valid samples only, in order (invalid ones carry instance-state changes).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(got); ++i) {
    if (!buffers_->infos[i].valid_data) continue;
    if (known_ && from_local_writer(buffers_->infos[i].publication_handle)) {
      bump(counters_.dds_local_dropped, std::uint64_t{1});
      continue;
    }
    std::memcpy(base + kept * sample_size_, buffers_->ptrs[i], sample_size_);
    if (from != nullptr) from[kept] = {WriterId::Path::dds, 0, buffers_->infos[i].publication_handle};
    ++kept;
  }
  if (got > 0) dds_return_loan(reader_, buffers_->ptrs.data(), got);
  bump(counters_.dds_samples, std::uint64_t{kept});
  return static_cast<long>(kept);
}

WaitResult CycloneReader::wait_for_data(std::chrono::nanoseconds timeout) noexcept {
  if (waitset_ <= 0) return WaitResult::error;  // outside view: the iceoryx WaitSet is waited on
  const dds_return_t rc = dds_waitset_wait(waitset_, nullptr, 0, to_duration(timeout));
  if (rc < 0) return WaitResult::error;
  return rc > 0 ? WaitResult::data : WaitResult::timeout;
}

}  // namespace hdrive::transport::detail
