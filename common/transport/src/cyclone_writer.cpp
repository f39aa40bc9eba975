// Cyclone writer: dds_write with listener-fed counters; as the outside view of an iceoryx
// publisher it announces the token and its network readers are recounted by the MatchMonitor.

#include <array>

#include "cyclone_detail.h"
#include "hdrive/transport/participant.h"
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
  auto* w = static_cast<CycloneWriter*>(arg);
  w->counters().matched.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
  if (w->match_monitor() != nullptr) w->match_monitor()->poke();
  else w->counters().network_readers.store(static_cast<std::int32_t>(s.current_count), std::memory_order_relaxed);
}
void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
  static_cast<CycloneWriter*>(arg)->counters().deadline_missed.store(s.total_count, std::memory_order_relaxed);
}
void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
  static_cast<CycloneWriter*>(arg)->counters().incompatible_qos.store(s.total_count, std::memory_order_relaxed);
}
void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
  static_cast<CycloneWriter*>(arg)->counters().liveliness_lost.store(s.total_count, std::memory_order_relaxed);
}

}  // namespace

CycloneWriter::CycloneWriter(CycloneParticipant& participant, const WriterSpec& spec)
    : PooledWriterBackend(spec.sample_size), counters_(spec.counters), iox_token_(spec.iox_token) {
  const dds_entity_t topic = participant.topic(spec.topic_index);
  dds_qos_t* q = make_qos(kTopics[spec.topic_index].profile, participant.config().qos);
  if (!iox_token_.empty()) {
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
  if (writer_ < 0) throw TransportError(dds_error(("creating writer for " + std::string(kTopics[spec.topic_index].name)).c_str(), writer_));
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
}

CycloneWriter::~CycloneWriter() {
  if (monitor_) monitor_->remove(this);
  if (writer_ > 0) dds_delete(writer_);
}

void CycloneWriter::recount_network_readers() noexcept {
  counters_.network_readers.store(count_network_readers(writer_, iox_token_), std::memory_order_relaxed);
}

WriteResult CycloneWriter::write(const void* sample) noexcept {
  bump(counters_.dds_samples, std::uint64_t{1});
  return dds_write(writer_, sample) == DDS_RETCODE_OK ? WriteResult::ok : WriteResult::error;
}

}  // namespace hdrive::transport::detail
