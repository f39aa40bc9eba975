#pragma once
// The in-memory backend's delivery (docs/transport.md, "In-memory backend"): per domain,
// partition and topic of this process one TopicBus that copies each written sample into the
// history of every attached reader. It stands in for a middleware in unit tests of the service
// loops, so it keeps what those loops rely on: KEEP_LAST depth (the oldest sample is
// overwritten), KEEP_ALL for commands (a full reader refuses the write, as a DDS writer fails
// after its max_blocking), transient-local for supervision (a new reader gets every writer's
// last sample), matched counts, and a wait that ends on data or at the timeout.
// Locking: one mutex per bus, held while samples are copied (a few hundred bytes); waits sleep on
// a condition variable of that mutex. That is fine for tests and is why deployments refuse this
// backend; nothing here allocates after attach().

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hdrive/transport/status.h"

namespace hdrive::transport::detail::memory {

/// A reader's history: a ring of `depth` samples.
class History {
 public:
  History(std::size_t sample_size, std::size_t depth, bool keep_all);
  /// Appends a copy; a full KEEP_LAST history drops its oldest, a full KEEP_ALL one refuses (false).
  bool push(const void* sample, const WriterId& from) noexcept;
  /// Moves up to `n` samples, oldest first, into `out` (and their writers into `from`, if not
  /// null); returns how many.
  std::size_t pop(unsigned char* out, WriterId* from, std::size_t n) noexcept;
  bool empty() const noexcept { return count_ == 0; }

 private:
  std::size_t sample_size_;
  std::size_t depth_;
  bool keep_all_;
  std::unique_ptr<unsigned char[]> ring_;
  std::unique_ptr<WriterId[]> from_;
  std::size_t head_ = 0;  // oldest sample
  std::size_t count_ = 0;
};

struct WriterPort {
  WriterCounters& counters;
  WriterId id;                            // unique per writer of the process (TopicBus::attach)
  std::unique_ptr<unsigned char[]> last;  // transient-local topics: the last sample written
  bool has_last = false;
};

struct ReaderPort {
  ReaderCounters& counters;
  History history;
  std::condition_variable data;
};

class TopicBus {
 public:
  /// The bus of kTopics[topic_index] on `domain` and `partition` in this process, created on
  /// first use and kept for the process's lifetime (endpoints may outlive any one participant).
  static TopicBus& of(std::uint32_t domain, const std::string& partition, std::size_t topic_index, std::size_t sample_size);

  TopicBus(std::size_t sample_size, bool transient_local);
  TopicBus(const TopicBus&) = delete;
  TopicBus& operator=(const TopicBus&) = delete;

  // Start-up and teardown: register an endpoint and update every matched count.
  void attach(WriterPort& w);
  void detach(WriterPort& w) noexcept;
  void attach(ReaderPort& r);
  void detach(ReaderPort& r) noexcept;

  /// Copies `sample` into every attached reader and wakes them; error when a KEEP_ALL reader was full.
  WriteResult deliver(WriterPort& from, const void* sample) noexcept;
  std::size_t take(ReaderPort& r, unsigned char* out, WriterId* from, std::size_t n) noexcept;
  WaitResult wait(ReaderPort& r, std::chrono::nanoseconds timeout) noexcept;

 private:
  void publish_matches() noexcept;  // with mutex_ held

  std::size_t sample_size_;
  bool transient_local_;
  std::mutex mutex_;
  std::vector<WriterPort*> writers_;
  std::vector<ReaderPort*> readers_;
};

}  // namespace hdrive::transport::detail::memory
