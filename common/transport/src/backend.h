#pragma once
// The transport backend interface (docs/transport.md, "Backends"): what a middleware provides for
// one participant, one writer and one reader. Writer<T> / Reader<T> (via WriterCore / ReaderCore)
// and Participant hold these and contain no vendor code. Implementations:
//   Cyclone DDS    cyclone_participant.cpp, cyclone_writer.cpp, cyclone_reader.cpp
//   Fast DDS       fast_participant.cpp, fast_writer.cpp, fast_reader.cpp
//   in-memory      memory_backend.cpp over memory_bus.h (one process, for unit tests)
// The iceoryx fast path is not a backend of its own: IoxFastPathWriter / IoxFastPathReader
// (iox_fast_path.h) compose raw iceoryx for local delivery with a DDS endpoint of the
// participant's backend for the outside view.
//
// Hot-path calls (loan, publish, release, write, take, wait_for_data) never throw and allocate
// nothing in this layer; constructors may do both.

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "hdrive/transport/status.h"

namespace hdrive::transport::detail {

/// Told by a DDS reader that samples arrived (from a middleware thread): the iceoryx composition
/// wakes the WaitSet its loop sleeps on. Only readers that are the outside view of an iceoryx
/// endpoint get one.
class DataNotifier {
 public:
  virtual void on_dds_data() noexcept = 0;

 protected:
  ~DataNotifier() = default;
};

/// What a backend needs to create a writer. The counters belong to the WriterCore (they outlive
/// the backend's listeners, and the iceoryx composition shares them with its DDS side).
struct WriterSpec {
  std::size_t topic_index;
  std::size_t sample_size;
  WriterCounters& counters;
  /// Non-empty: this DDS writer is the outside view of an iceoryx publisher with this token
  /// (announce it; count only the matched readers that are not on that iceoryx as network_readers).
  std::string iox_token;
};

struct ReaderSpec {
  std::size_t topic_index;
  std::size_t sample_size;
  ReaderCounters& counters;
  /// Non-empty: this DDS reader is the outside view of an iceoryx subscriber with this token
  /// (announce it, drop samples of writers with the same token, call `notify` on data).
  std::string iox_token;
  DataNotifier* notify = nullptr;
};

/// One writer's middleware side. Single-threaded: the writer's thread calls everything.
class WriterBackend {
 public:
  virtual ~WriterBackend() = default;
  /// A buffer for one sample (contents unspecified), or nullptr when none is free.
  virtual void* loan() noexcept = 0;
  /// Writes a buffer from loan() and ends the loan, also on error.
  virtual WriteResult publish(void* sample) noexcept = 0;
  /// Ends a loan without writing.
  virtual void release(void* sample) noexcept = 0;
  /// Copying write of caller storage.
  virtual WriteResult write(const void* sample) noexcept = 0;
  virtual bool shm_in_use() const noexcept = 0;
  /// True when loan() hands out zero-copy buffers (iceoryx chunks, DataWriter loans).
  virtual bool loans_in_use() const noexcept = 0;
};

/// One reader's middleware side. Single-threaded: the reader's thread calls everything.
class ReaderBackend {
 public:
  virtual ~ReaderBackend() = default;
  /// Takes up to `n` (1..ReaderCore::kMaxBatch) valid samples, oldest first, into `out`
  /// (sample_size apart) and, when `from` is not null, each one's writer into from[i]; returns
  /// how many, or -1 on a middleware error.
  virtual long take(unsigned char* out, WriterId* from, std::size_t n) noexcept = 0;
  virtual WaitResult wait_for_data(std::chrono::nanoseconds timeout) noexcept = 0;
  virtual bool shm_in_use() const noexcept = 0;
  /// Diagnostic (may read /proc): the last take read its first sample in place from shared memory.
  virtual bool last_take_was_zero_copy() const { return false; }
};

/// One participant's middleware side: creates the endpoints (start-up only; throws
/// TransportError when the middleware refuses).
class ParticipantBackend {
 public:
  virtual ~ParticipantBackend() = default;
  virtual std::unique_ptr<WriterBackend> make_writer(const WriterSpec& spec) = 0;
  virtual std::unique_ptr<ReaderBackend> make_reader(const ReaderSpec& spec) = 0;
};

}  // namespace hdrive::transport::detail

namespace hdrive::transport {
struct TransportConfig;
}

namespace hdrive::transport::detail {

// The backends, one factory each (Participant picks one by TransportConfig::vendor).
// `iox_token` is announced in the participant's USER_DATA ("" = no iceoryx fast path).
std::unique_ptr<ParticipantBackend> make_cyclone_participant(const TransportConfig& config, const std::string& iox_token);
std::unique_ptr<ParticipantBackend> make_fast_participant(const TransportConfig& config, const std::string& iox_token);
std::unique_ptr<ParticipantBackend> make_memory_participant(const TransportConfig& config);

}  // namespace hdrive::transport::detail
