// Fast DDS writer: listener-fed counters, DataWriter loans (data-sharing) for plain types.

#include "fast_detail.h"

#include <algorithm>
#include <vector>

namespace hdrive::transport::detail::fast {

// Listener callbacks run on Fast DDS threads; they only store into atomics.
class Writer::Listener : public dds::DataWriterListener {
 public:
  Listener(WriterCounters& c, const State& state, bool iox) : c_(c), state_(state), iox_(iox) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    c_.matched.store(s.current_count, std::memory_order_relaxed);
    // Fast DDS 2.9 cannot list matched readers (get_matched_subscriptions is unsupported), so
    // the readers on our iceoryx are tracked one match event at a time.
    if (iox_) {
      const auto it = std::find(local_.begin(), local_.end(), s.last_subscription_handle);
      if (s.current_count_change > 0 && it == local_.end() && state_.local_peers.contains_handle(s.last_subscription_handle))
        local_.push_back(s.last_subscription_handle);
      if (s.current_count_change < 0 && it != local_.end()) local_.erase(it);
    }
    c_.network_readers.store(s.current_count - static_cast<std::int32_t>(local_.size()), std::memory_order_relaxed);
  }
  void on_offered_deadline_missed(dds::DataWriter*, const dds::OfferedDeadlineMissedStatus& s) override {
    c_.deadline_missed.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }
  void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& s) override {
    c_.incompatible_qos.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    c_.liveliness_lost.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }

 private:
  WriterCounters& c_;
  const State& state_;
  bool iox_;
  std::vector<dds::InstanceHandle_t> local_;  // matched readers on our iceoryx (listener thread only)
};

Writer::Writer(Participant& participant, const WriterSpec& spec)
    : PooledWriterBackend(spec.sample_size),
      state_(&participant.state()),
      ops_(&type_ops(spec.topic_index)),
      counters_(spec.counters),
      listener_(std::make_unique<Listener>(spec.counters, participant.state(), !spec.iox_token.empty())) {
  const std::string& iox_token = spec.iox_token;
  dds::Topic* topic = state_->topic(spec.topic_index);
  type_ = state_->participant->find_type(topic->get_type_name());
  const QosProfile profile = kTopics[spec.topic_index].profile;
  // With the iceoryx fast path, local readers get the sample there: no data-sharing on DDS.
  dds::DataWriterQos q = writer_qos(profile, participant.config().qos, state_->shm && iox_token.empty());
  if (!iox_token.empty()) q.user_data().data_vec(token_octets(iox_token));
  writer_ = state_->publisher->create_datawriter(topic, q, listener_.get(),
                                                 dds::StatusMask::publication_matched() << dds::StatusMask::offered_deadline_missed()
                                                     << dds::StatusMask::offered_incompatible_qos() << dds::StatusMask::liveliness_lost());
  if (writer_ == nullptr) throw TransportError("Fast DDS: creating writer for " + std::string(kTopics[spec.topic_index].name) + " failed");
  scratch_ = type_->createData();
  // A trial loan: loan_sample works for plain types; the loan lies in a /dev/shm segment when
  // data-sharing delivery is active for this writer.
  void* trial = nullptr;
  if (writer_->loan_sample(trial, dds::DataWriter::LoanInitializationKind::CONSTRUCTED_LOAN_INITIALIZATION) == ReturnCode_t::RETCODE_OK) {
    loans_ = true;
    shm_ = in_shared_memory_segment(trial);
    writer_->discard_loan(trial);
  }
}

Writer::~Writer() {
  if (scratch_ != nullptr) type_->deleteData(scratch_);
  state_->publisher->delete_datawriter(writer_);
}

WriteResult Writer::write(const void* c_sample) noexcept {
  bump(counters_.dds_samples, std::uint64_t{1});
  if (loans_) {
    void* s = nullptr;
    if (writer_->loan_sample(s, dds::DataWriter::LoanInitializationKind::CONSTRUCTED_LOAN_INITIALIZATION) == ReturnCode_t::RETCODE_OK) {
      ops_->to_fast(c_sample, s);
      if (writer_->write(s)) return WriteResult::ok;
      writer_->discard_loan(s);
      return WriteResult::error;
    }
  }
  ops_->to_fast(c_sample, scratch_);
  return writer_->write(scratch_) ? WriteResult::ok : WriteResult::error;
}

}  // namespace hdrive::transport::detail::fast
