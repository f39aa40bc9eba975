#pragma once
// The Fast DDS 2.9 backend (backend.h): its participant, writer and reader classes and the
// helpers shared by fast_participant.cpp, fast_writer.cpp, fast_reader.cpp, fast_qos.cpp and
// fast_types.cpp. The API's message types stay the idlc C structs; this backend
// converts them field by field to and from the fastddsgen classes (fast_types.cpp).

#include <fastdds/dds/core/LoanableCollection.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <string>
#include <vector>
#include <cstddef>
#include <memory>

#include "backend.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/status.h"
#include "hdrive/transport/topics.h"
#include "loan_pool.h"

namespace hdrive::transport::detail::fast {

namespace dds = eprosima::fastdds::dds;

/// Per-topic type operations generated from the signals field lists (fast_types.cpp).
struct TypeOps {
  /// A new type support object (the generated *PubSubType, see fast_types.cpp for is_plain).
  dds::TopicDataType* (*make_type)();
  /// C struct (idlc) -> fastddsgen object, field by field.
  void (*to_fast)(const void* c_sample, void* fast_sample) noexcept;
  /// fastddsgen object -> C struct (idlc), field by field.
  void (*from_fast)(const void* fast_sample, void* c_sample) noexcept;
};

/// The operations of kTopics[index].
const TypeOps& type_ops(std::size_t topic_index);

/// QoS of the four profiles (fast_qos.cpp); `data_sharing` enables data-sharing delivery (AUTO:
/// used when the type is bounded and unkeyed and the peer is on this host).
dds::DataWriterQos writer_qos(QosProfile profile, const QosSettings& settings, bool data_sharing);
dds::DataReaderQos reader_qos(QosProfile profile, const QosSettings& settings, bool data_sharing);
/// History depth of a fast-path writer over data-sharing (its pool; see writer_qos).
inline constexpr std::int32_t kDataSharingFastPathDepth = 128;
/// Whether a profile is meant to go through shared memory (fast_path, telemetry), as on Cyclone.
bool profile_uses_shm(QosProfile profile) noexcept;

/// True when `address` lies in a mapping of a file under /dev/shm (a Fast DDS data-sharing
/// segment). Reads /proc/self/maps: start-up and diagnostics only, never on the hot path.
bool in_shared_memory_segment(const void* address);

/// An untyped loan target for DataReader::take: always empty on entry (owns, maximum 0), so Fast
/// DDS lends its own samples, which are returned with return_loan.
class LoanedSamples : public dds::LoanableCollection {
 protected:
  void resize(size_type) override {}
};

/// GUID prefixes of the participants on our iceoryx domain (their USER_DATA carries our token):
/// their fast-path samples reach this process over iceoryx, so DDS copies from them are dropped
/// and their readers need no DDS write. Append-only: the discovery thread adds, loops read.
class LocalPeers {
 public:
  static constexpr std::size_t kCapacity = 512;
  void add(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) noexcept;
  bool contains(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const noexcept;
  /// True when the endpoint behind `handle` (a matched writer's or reader's) is on our iceoryx.
  bool contains_handle(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const noexcept;

 private:
  std::array<eprosima::fastrtps::rtps::GuidPrefix_t, kCapacity> prefixes_{};
  std::atomic<std::size_t> count_{0};
};

/// The Fast DDS entities of one Participant.
struct State {
  /// Records the participants that announce our iceoryx token (discovery thread).
  class Discovery : public dds::DomainParticipantListener {
   public:
    explicit Discovery(State& s) : s_(s) {}
    void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

   private:
    State& s_;
  };
  std::string iox_token;  ///< "" when this participant has no iceoryx fast path
  LocalPeers local_peers;
  Discovery discovery{*this};
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::array<dds::Topic*, kTopics.size()> topics{};
  bool shm = false;  ///< SHM transport and data-sharing enabled for this participant
  /// The topic of kTopics[index] (type registered), created on first use.
  dds::Topic* topic(std::size_t index);
};

/// The Participant backend: owns the State.
class Participant final : public ParticipantBackend {
 public:
  Participant(const TransportConfig& config, const std::string& iox_token);
  ~Participant() override;
  std::unique_ptr<WriterBackend> make_writer(const WriterSpec& spec) override;
  std::unique_ptr<ReaderBackend> make_reader(const ReaderSpec& spec) override;
  const TransportConfig& config() const noexcept { return config_; }
  State& state() noexcept { return *state_; }

 private:
  TransportConfig config_;
  std::unique_ptr<State> state_;
};

class Writer final : public PooledWriterBackend {
 public:
  /// `spec.iox_token` non-empty: the fast path goes over iceoryx; announce the token and count
  /// the matched readers that are not on our iceoryx (WriterCounters::network_readers).
  Writer(Participant& participant, const WriterSpec& spec);
  ~Writer() override;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Converts `c_sample` into a DataWriter loan (zero-copy, data-sharing) when loans work, else
  /// into a writer-owned sample, and writes it.
  WriteResult write(const void* c_sample) noexcept override;
  bool shm_in_use() const noexcept override { return shm_; }
  bool loans_in_use() const noexcept override { return loans_; }

 private:
  class Listener;
  State* state_;
  const TypeOps* ops_;
  WriterCounters& counters_;
  std::unique_ptr<Listener> listener_;
  dds::TypeSupport type_;
  dds::DataWriter* writer_ = nullptr;
  void* scratch_ = nullptr;  // fastddsgen sample for the copying path
  bool loans_ = false;
  bool shm_ = false;
};

class Reader final : public ReaderBackend {
 public:
  /// `spec.notify` non-null: the fast path goes over iceoryx; DATA_AVAILABLE calls
  /// notify->on_dds_data() and take() drops samples of writers on our iceoryx.
  Reader(Participant& participant, const ReaderSpec& spec);
  ~Reader() override;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  long take(unsigned char* out, WriterId* from, std::size_t n) noexcept override;
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept override;
  bool shm_in_use() const noexcept override { return shm_; }
  /// The first sample lent by the last successful take lay in a data-sharing segment.
  bool last_take_was_zero_copy() const override { return in_shared_memory_segment(last_loan_); }

 private:
  class Listener;
  State* state_;
  const TypeOps* ops_;
  std::size_t sample_size_;
  ReaderCounters& counters_;
  std::unique_ptr<Listener> listener_;
  dds::DataReader* reader_ = nullptr;
  dds::WaitSet waitset_;
  dds::ConditionSeq active_;
  bool iox_ = false;
  const void* last_loan_ = nullptr;
  bool shm_ = false;
};

/// Creates the participant, publisher and subscriber for `config` (fast_participant.cpp);
/// `iox_token` is announced in the participant's USER_DATA ("" = no iceoryx fast path).
std::unique_ptr<State> create_state(const TransportConfig& config, const std::string& iox_token);

/// The bytes of an iceoryx token for a USER_DATA policy.
std::vector<eprosima::fastrtps::rtps::octet> token_octets(const std::string& token);
void destroy_state(State& state) noexcept;

}  // namespace hdrive::transport::detail::fast
