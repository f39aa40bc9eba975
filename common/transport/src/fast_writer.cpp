// Fast DDS writer: listener-fed counters, DataWriter loans (data-sharing) for plain types.

#include "fast_detail.h"

namespace hdrive::transport::detail::fast {

// Listener callbacks run on Fast DDS threads; they only store into atomics.
class Writer::Listener : public dds::DataWriterListener {
 public:
  explicit Listener(WriterCounters& c) : c_(c) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    c_.matched.store(s.current_count, std::memory_order_relaxed);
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
};

Writer::Writer(Participant& participant, std::size_t topic_index, WriterCounters& counters)
    : state_(participant.fast_state()), ops_(&type_ops(topic_index)), listener_(std::make_unique<Listener>(counters)) {
  dds::Topic* topic = state_->topic(topic_index);
  type_ = participant.fast_state()->participant->find_type(topic->get_type_name());
  const QosProfile profile = kTopics[topic_index].profile;
  writer_ = state_->publisher->create_datawriter(topic, writer_qos(profile, participant.config().qos, state_->shm), listener_.get(),
                                                 dds::StatusMask::publication_matched() << dds::StatusMask::offered_deadline_missed()
                                                     << dds::StatusMask::offered_incompatible_qos() << dds::StatusMask::liveliness_lost());
  if (writer_ == nullptr) throw TransportError("Fast DDS: creating writer for " + std::string(kTopics[topic_index].name) + " failed");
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
