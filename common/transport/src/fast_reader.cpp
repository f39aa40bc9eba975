// Fast DDS reader: listener-fed counters, waitset on DATA_AVAILABLE, loaned take (in place from
// the writer's segment with data-sharing and plain types) converted into the caller's C structs.

#include <cstring>

#include "fast_detail.h"

namespace hdrive::transport::detail::fast {

namespace {

/// The writer's GUID (a publication handle is its 16 bytes) as a WriterId.
WriterId writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) noexcept {
  WriterId id{WriterId::Path::dds, 0, 0};
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;
  std::memcpy(&id.hi, bytes, 8);
  std::memcpy(&id.lo, bytes + 8, 8);
  return id;
}

}  // namespace

class Reader::Listener : public dds::DataReaderListener {
 public:
  Listener(ReaderCounters& c, DataNotifier* notify) : c_(c), notify_(notify) {}
  void on_data_available(dds::DataReader*) override {
    if (notify_ != nullptr) notify_->on_dds_data();
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    c_.matched.store(s.current_count, std::memory_order_relaxed);
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
    c_.alive.store(s.alive_count, std::memory_order_relaxed);
    c_.not_alive.store(s.not_alive_count, std::memory_order_relaxed);
    if (s.not_alive_count_change > 0)
      c_.liveliness_lost.fetch_add(static_cast<std::uint64_t>(s.not_alive_count_change), std::memory_order_relaxed);
  }
  void on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus& s) override {
    c_.deadline_missed.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& s) override {
    c_.incompatible_qos.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    c_.samples_lost.fetch_add(static_cast<std::uint64_t>(s.total_count_change), std::memory_order_relaxed);
  }

 private:
  ReaderCounters& c_;
  DataNotifier* notify_;
};

Reader::Reader(Participant& participant, const ReaderSpec& spec)
    : state_(&participant.state()), ops_(&type_ops(spec.topic_index)), sample_size_(spec.sample_size), counters_(spec.counters),
      listener_(std::make_unique<Listener>(spec.counters, spec.notify)), iox_(spec.notify != nullptr) {
  dds::Topic* topic = state_->topic(spec.topic_index);
  const QosProfile profile = kTopics[spec.topic_index].profile;
  dds::DataReaderQos q = reader_qos(profile, participant.config().qos, state_->shm && !iox_);
  if (iox_) q.user_data().data_vec(token_octets(state_->iox_token));
  // Without iceoryx, DATA_AVAILABLE stays out of the listener mask so that it drives the status
  // condition; with it, the listener wakes the iceoryx WaitSet the loop sleeps on.
  dds::StatusMask mask = dds::StatusMask::subscription_matched() << dds::StatusMask::liveliness_changed()
                         << dds::StatusMask::requested_deadline_missed() << dds::StatusMask::requested_incompatible_qos()
                         << dds::StatusMask::sample_lost();
  if (iox_) mask << dds::StatusMask::data_available();
  reader_ = state_->subscriber->create_datareader(topic, q, listener_.get(), mask);
  if (reader_ == nullptr) throw TransportError("Fast DDS: creating reader for " + std::string(kTopics[spec.topic_index].name) + " failed");
  shm_ = state_->shm && profile_uses_shm(profile) && q.data_sharing().kind() != dds::OFF;
  dds::StatusCondition& cond = reader_->get_statuscondition();
  cond.set_enabled_statuses(dds::StatusMask::data_available());
  waitset_.attach_condition(cond);
  active_.reserve(1);
}

Reader::~Reader() {
  waitset_.detach_condition(reader_->get_statuscondition());
  state_->subscriber->delete_datareader(reader_);
}

long Reader::take(unsigned char* base, WriterId* from, std::size_t capacity) noexcept {
  const std::size_t sample_size = sample_size_;
  ReaderCounters& counters = counters_;
  LoanedSamples data;
  dds::SampleInfoSeq infos;
  const ReturnCode_t rc = reader_->take(data, infos, static_cast<std::int32_t>(capacity));
  if (rc == ReturnCode_t::RETCODE_NO_DATA) return 0;
  if (rc != ReturnCode_t::RETCODE_OK) return -1;
  std::size_t kept = 0;
  for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
    if (!infos[i].valid_data) continue;
    if (iox_ && state_->local_peers.contains_handle(infos[i].publication_handle)) {
      counters.dds_local_dropped.fetch_add(1, std::memory_order_relaxed);  // came over iceoryx
      continue;
    }
    const void* sample = data.buffer()[i];
    ops_->from_fast(sample, base + kept * sample_size);
    // With data-sharing the writer may have reused the slot while we copied: drop such a sample.
    if (!reader_->is_sample_valid(sample, &infos[i])) {
      counters.samples_lost.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if (kept == 0) last_loan_ = sample;
    if (from != nullptr) from[kept] = writer_id(infos[i].publication_handle);
    ++kept;
  }
  reader_->return_loan(data, infos);
  counters.dds_samples.fetch_add(kept, std::memory_order_relaxed);
  return static_cast<long>(kept);
}

WaitResult Reader::wait_for_data(std::chrono::nanoseconds timeout) noexcept {
  if (reader_->get_unread_count() > 0) return WaitResult::data;  // left over by a partial take
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(secs.count()),
                                         static_cast<std::uint32_t>((timeout - secs).count()));
  const ReturnCode_t rc = waitset_.wait(active_, d);
  if (rc == ReturnCode_t::RETCODE_TIMEOUT) return WaitResult::timeout;
  return rc == ReturnCode_t::RETCODE_OK ? WaitResult::data : WaitResult::error;
}

}  // namespace hdrive::transport::detail::fast
