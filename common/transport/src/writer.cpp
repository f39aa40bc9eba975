// WriterCore: the iceoryx fast path plus a DDS writer (Cyclone or Fast DDS) for readers off our
// iceoryx, or a DDS writer alone with a fixed pool of loan slots (see writer.h).

#include "hdrive/transport/writer.h"

#include <array>
#include <cstring>

#include "cyclone_detail.h"
#include "fast_detail.h"
#include "iox_path.h"
#include "match_monitor.h"

namespace hdrive::transport::detail {

namespace {

/// Matched readers of a Cyclone writer that do not announce `token`: they need the DDS copy.
std::int32_t count_network_readers(dds_entity_t writer, const std::string& token) {
  constexpr std::size_t kMax = 256;
  std::array<dds_instance_handle_t, kMax> handles{};
  const dds_return_t n = dds_get_matched_subscriptions(writer, handles.data(), kMax);
  if (n < 0) return 0;
  std::int32_t network = n > static_cast<dds_return_t>(kMax) ? n - static_cast<dds_return_t>(kMax) : 0;
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(kMax); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, handles[static_cast<std::size_t>(i)]);
    if (ep == nullptr || !has_user_data(ep->qos, token)) ++network;
    if (ep != nullptr) dds_builtintopic_free_endpoint(ep);
  }
  return network;
}

// Listener callbacks run on Cyclone threads; they only store into atomics. With the iceoryx fast
// path the network readers are recounted by the participant's MatchMonitor (asking Cyclone from
// inside its own listener can deadlock its discovery).
void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  auto* core = static_cast<WriterCore*>(arg);
  core->counters().matched.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
  if (core->match_monitor() != nullptr) core->match_monitor()->poke();
  else core->counters().network_readers.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
}
void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
  static_cast<WriterCore*>(arg)->counters().deadline_missed.store(s.total_count, std::memory_order_relaxed);
}
void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
  static_cast<WriterCore*>(arg)->counters().incompatible_qos.store(s.total_count, std::memory_order_relaxed);
}
void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
  static_cast<WriterCore*>(arg)->counters().liveliness_lost.store(s.total_count, std::memory_order_relaxed);
}

}  // namespace

WriterCore::WriterCore(Participant& participant, std::size_t topic_index, std::size_t sample_size)
    : sample_size_(sample_size) {
  slot_stride_ = (sample_size_ + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
  const bool fast_path = kTopics[topic_index].profile == QosProfile::fast_path;
  if (participant.shm_enabled() && fast_path) {
    iox_token_ = participant.iox_token();
    iox_ = std::make_unique<iox_path::Publisher>(participant.config(), topic_index, sample_size);
    copy_ = std::make_unique<std::max_align_t[]>(slot_stride_);
    shm_ = true;
    zero_copy_ = true;
    loans_ = true;
  }
  if (participant.fast_state() != nullptr) {
    fast_ = std::make_unique<fast::Writer>(participant, topic_index, counters_, iox_token_);
    if (!iox_) {
      shm_ = fast_->shm_in_use();
      loans_ = fast_->loans_in_use();
      fallback_ = std::make_unique<std::max_align_t[]>(slot_stride_ * kMaxLoans);
    }
    return;
  }
  const EntityHandle topic = participant.topic(topic_index);
  dds_qos_t* q = make_qos(kTopics[topic_index].profile, participant.config().qos);
  if (iox_) {
    dds_qset_userdata(q, iox_token_.data(), iox_token_.size());
    monitor_ = participant.match_monitor();
  }
  dds_listener_t* l = dds_create_listener(this);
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
  if (dds_get_publication_matched_status(writer_, &pm) == DDS_RETCODE_OK) {
    seed(counters_.matched, static_cast<std::int32_t>(pm.current_count));
    if (!monitor_) seed(counters_.network_readers, static_cast<std::int32_t>(pm.current_count));
  }
  if (dds_get_offered_incompatible_qos_status(writer_, &iq) == DDS_RETCODE_OK) seed(counters_.incompatible_qos, std::uint64_t{iq.total_count});
  if (monitor_) monitor_->add(this);
  else fallback_ = std::make_unique<std::max_align_t[]>(slot_stride_ * kMaxLoans);
}

WriterCore::~WriterCore() {
  if (monitor_) monitor_->remove(this);
  if (!fast_ && writer_ > 0) dds_delete(writer_);
}

void WriterCore::recount_network_readers() noexcept {
  counters_.network_readers.store(count_network_readers(writer_, iox_token_), std::memory_order_relaxed);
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
  if (iox_) {
    sample = iox_->loan();
    if (sample == nullptr) return nullptr;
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

WriteResult WriterCore::write_dds(const void* sample) noexcept {
  bump(counters_.dds_samples, std::uint64_t{1});
  if (fast_) return fast_->write(sample);
  return dds_write(writer_, sample) == DDS_RETCODE_OK ? WriteResult::ok : WriteResult::error;
}

WriteResult WriterCore::publish(void* sample) noexcept {
  --outstanding_;
  if (iox_) {
    // The chunk belongs to the readers once published: keep a copy for DDS first, only when a
    // reader off our iceoryx needs one (a local reader never pays for a remote one).
    const bool network = counters_.network_readers.load(std::memory_order_relaxed) > 0;
    if (network) std::memcpy(copy_.get(), sample, sample_size_);
    iox_->publish(sample);
    bump(counters_.iox_samples, std::uint64_t{1});
    return network ? write_dds(copy_.get()) : WriteResult::ok;
  }
  const WriteResult r = write_dds(sample);
  std::size_t slot = 0;
  if (is_fallback(sample, &slot)) fallback_used_ &= ~(1u << slot);
  return r;
}

void WriterCore::release(void* sample) noexcept {
  std::size_t slot = 0;
  if (iox_) iox_->release(sample);
  else if (is_fallback(sample, &slot)) fallback_used_ &= ~(1u << slot);
  --outstanding_;
}

WriteResult WriterCore::write(const void* sample) noexcept {
  if (!iox_) return write_dds(sample);
  void* chunk = loan();
  if (chunk == nullptr) return WriteResult::error;
  std::memcpy(chunk, sample, sample_size_);
  return publish(chunk);
}

bool WriterCore::wait_for_match(std::int32_t readers, std::chrono::nanoseconds timeout) const noexcept {
  return wait_for_count(counters_.matched, readers, timeout);
}

}  // namespace hdrive::transport::detail
