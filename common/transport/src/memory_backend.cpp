// The in-memory backend (backend.h, memory_bus.h): participants of one process on the same
// domain and partition exchange samples through TopicBus copies, without a middleware. For unit
// tests of the service loops; run_service refuses it (another process would never match).

#include <memory>

#include "backend.h"
#include "hdrive/transport/topics.h"
#include "hdrive/transport/transport_config.h"
#include "loan_pool.h"
#include "memory_bus.h"

namespace hdrive::transport::detail::memory {

namespace {

/// KEEP_ALL (command profile) is bounded here: a reader holds at most this many unread commands.
constexpr std::size_t kKeepAllCapacity = 256;
/// Supervision topics are KEEP_LAST(1) per instance in DDS; this backend has no instances, so a
/// reader keeps the last few samples of all writers (one per writer in the graphs we test).
constexpr std::size_t kSupervisionDepth = 16;

std::size_t depth_of(QosProfile profile, const QosSettings& q) {
  switch (profile) {
    case QosProfile::fast_path: return static_cast<std::size_t>(q.fast_path_depth);
    case QosProfile::telemetry: return static_cast<std::size_t>(q.telemetry_depth);
    case QosProfile::supervision: return kSupervisionDepth;
    case QosProfile::command: return kKeepAllCapacity;
  }
  return 1;
}

class Writer final : public PooledWriterBackend {
 public:
  Writer(TopicBus& bus, const WriterSpec& spec) : PooledWriterBackend(spec.sample_size), bus_(bus), port_{spec.counters, {}, {}, false} {
    bus_.attach(port_);
  }
  ~Writer() override { bus_.detach(port_); }
  WriteResult write(const void* sample) noexcept override { return bus_.deliver(port_, sample); }
  bool shm_in_use() const noexcept override { return false; }
  bool loans_in_use() const noexcept override { return false; }  // pool slots, copied on publish

 private:
  TopicBus& bus_;
  WriterPort port_;
};

class Reader final : public ReaderBackend {
 public:
  Reader(TopicBus& bus, const ReaderSpec& spec, std::size_t depth)
      : bus_(bus), port_{spec.counters, History(spec.sample_size, depth, kTopics[spec.topic_index].profile == QosProfile::command), {}} {
    bus_.attach(port_);
  }
  ~Reader() override { bus_.detach(port_); }
  long take(unsigned char* out, WriterId* from, std::size_t n) noexcept override {
    return static_cast<long>(bus_.take(port_, out, from, n));
  }
  WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept override { return bus_.wait(port_, timeout); }
  bool shm_in_use() const noexcept override { return false; }

 private:
  TopicBus& bus_;
  ReaderPort port_;
};

class Participant final : public ParticipantBackend {
 public:
  explicit Participant(const TransportConfig& config) : config_(config) {}
  std::unique_ptr<WriterBackend> make_writer(const WriterSpec& spec) override {
    return std::make_unique<Writer>(bus(spec.topic_index, spec.sample_size), spec);
  }
  std::unique_ptr<ReaderBackend> make_reader(const ReaderSpec& spec) override {
    const std::size_t depth = depth_of(kTopics[spec.topic_index].profile, config_.qos);
    return std::make_unique<Reader>(bus(spec.topic_index, spec.sample_size), spec, depth);
  }

 private:
  TopicBus& bus(std::size_t topic_index, std::size_t sample_size) {
    return TopicBus::of(config_.domain, config_.partition, topic_index, sample_size);
  }
  TransportConfig config_;
};

}  // namespace

}  // namespace hdrive::transport::detail::memory

namespace hdrive::transport::detail {

std::unique_ptr<ParticipantBackend> make_memory_participant(const TransportConfig& config) {
  return std::make_unique<memory::Participant>(config);
}

}  // namespace hdrive::transport::detail
