#pragma once
// The Cyclone DDS backend (backend.h): its participant, writer and reader classes and the
// helpers they share (cyclone_participant.cpp, cyclone_writer.cpp, cyclone_reader.cpp,
// cyclone_qos.cpp, cyclone_types.cpp).

#include <dds/dds.h>
#include <dds/ddsc/dds_loan_api.h>

#include <atomic>
#include <chrono>
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "backend.h"
#include "hdrive/transport/qos_profile.h"
#include "hdrive/transport/topics.h"
#include "hdrive/transport/transport_config.h"
#include "loan_pool.h"

namespace hdrive::transport::detail {

/// The generated descriptor of kTopics[index]; its type name is checked against kTopics.
const dds_topic_descriptor_t& descriptor(std::size_t topic_index);

/// A new QoS object for `profile` (caller deletes with dds_delete_qos).
dds_qos_t* make_qos(QosProfile profile, const QosSettings& settings);

/// "what: dds_strretcode(rc)" for exceptions.
std::string dds_error(const char* what, dds_return_t rc);

inline dds_duration_t seconds_to_duration(double s) { return static_cast<dds_duration_t>(s * 1e9); }

/// Stores `value` into a listener-fed counter unless a listener has already written it.
template <class V>
void seed(std::atomic<V>& counter, V value) noexcept {
  V expected{};
  counter.compare_exchange_strong(expected, value, std::memory_order_relaxed);
}

/// True when `qos` carries USER_DATA equal to `token` (a non-empty iceoryx token).
bool has_user_data(const dds_qos_t* qos, const std::string& token);

inline dds_duration_t to_duration(std::chrono::nanoseconds d) { return static_cast<dds_duration_t>(d.count()); }

class MatchMonitor;

/// A DDS domain participant with its publisher and subscriber in the configured partition and
/// the topics created on demand. Cyclone's own iceoryx integration stays off (the fast path
/// uses iceoryx directly, iox_fast_path.h), which saves its listener-thread hop per delivery.
class CycloneParticipant final : public ParticipantBackend {
 public:
  CycloneParticipant(const TransportConfig& config, const std::string& iox_token);
  ~CycloneParticipant() override;
  std::unique_ptr<WriterBackend> make_writer(const WriterSpec& spec) override;
  std::unique_ptr<ReaderBackend> make_reader(const ReaderSpec& spec) override;

  const TransportConfig& config() const noexcept { return config_; }
  dds_entity_t participant() const noexcept { return participant_; }
  dds_entity_t publisher() const noexcept { return publisher_; }
  dds_entity_t subscriber() const noexcept { return subscriber_; }
  /// The topic entity of kTopics[index], created on first use.
  dds_entity_t topic(std::size_t index);
  /// With the iceoryx fast path: who recounts the writers' network readers; else nullptr.
  MatchMonitor* match_monitor() const noexcept { return monitor_.get(); }

 private:
  TransportConfig config_;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  std::array<dds_entity_t, kTopics.size()> topics_{};
  std::unique_ptr<MatchMonitor> monitor_;  // destroyed first: its thread uses the writers' entities
};

/// A Cyclone writer: dds_write of pool slots or caller storage; listener-fed counters.
class CycloneWriter final : public PooledWriterBackend {
 public:
  CycloneWriter(CycloneParticipant& participant, const WriterSpec& spec);
  ~CycloneWriter() override;
  WriteResult write(const void* sample) noexcept override;
  bool shm_in_use() const noexcept override { return false; }
  bool loans_in_use() const noexcept override { return false; }

  WriterCounters& counters() noexcept { return counters_; }
  /// Asks which matched readers are off our iceoryx (MatchMonitor's thread, never the loop).
  void recount_network_readers() noexcept;
  /// The participant's monitor, poked by this writer's match listener (null without iceoryx).
  MatchMonitor* match_monitor() const noexcept { return monitor_; }

 private:
  WriterCounters& counters_;
  std::string iox_token_;
  MatchMonitor* monitor_ = nullptr;
  dds_entity_t writer_ = 0;
};

/// A Cyclone reader: dds_take copied into the caller's buffers; alone it waits on a waitset with
/// a read condition, as the outside view of an iceoryx subscriber it wakes that one instead.
class CycloneReader final : public ReaderBackend {
 public:
  CycloneReader(CycloneParticipant& participant, const ReaderSpec& spec);
  ~CycloneReader() override;
  long take(unsigned char* out, WriterId* from, std::size_t n) noexcept override;
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept override;
  bool shm_in_use() const noexcept override { return false; }

 private:
  struct Buffers;
  struct KnownWriters;
  bool from_local_writer(std::uint64_t publication_handle) noexcept;

  std::size_t sample_size_;
  ReaderCounters& counters_;
  std::string iox_token_;
  dds_entity_t reader_ = 0;
  dds_entity_t waitset_ = 0;
  std::unique_ptr<Buffers> buffers_;     // pointer and sample-info arrays, sized at construction
  std::unique_ptr<KnownWriters> known_;  // with iceoryx: which writers are on our iceoryx
};

}  // namespace hdrive::transport::detail
