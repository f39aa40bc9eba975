// The in-memory backend's delivery: reader histories and the per-topic bus (memory_bus.h).

#include "memory_bus.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <map>
#include <tuple>

#include "hdrive/transport/topics.h"

namespace hdrive::transport::detail::memory {

History::History(std::size_t sample_size, std::size_t depth, bool keep_all)
    : sample_size_(sample_size), depth_(depth < 1 ? 1 : depth), keep_all_(keep_all),
      ring_(std::make_unique<unsigned char[]>(sample_size_ * depth_)), from_(std::make_unique<WriterId[]>(depth_)) {}

bool History::push(const void* sample, const WriterId& from) noexcept {
  if (count_ == depth_) {
    if (keep_all_) return false;
    head_ = (head_ + 1) % depth_;  // KEEP_LAST: the oldest goes
    --count_;
  }
  const std::size_t slot = (head_ + count_) % depth_;
  std::memcpy(&ring_[slot * sample_size_], sample, sample_size_);
  from_[slot] = from;
  ++count_;
  return true;
}

std::size_t History::pop(unsigned char* out, WriterId* from, std::size_t n) noexcept {
  std::size_t got = 0;
  for (; got < n && count_ > 0; ++got, --count_) {
    std::memcpy(out + got * sample_size_, &ring_[head_ * sample_size_], sample_size_);
    if (from != nullptr) from[got] = from_[head_];
    head_ = (head_ + 1) % depth_;
  }
  return got;
}

TopicBus& TopicBus::of(std::uint32_t domain, const std::string& partition, std::size_t topic_index, std::size_t sample_size) {
  using Key = std::tuple<std::uint32_t, std::string, std::size_t>;
  // Never destroyed: a Participant in static storage may detach after other statics are gone.
  static auto* buses = new std::map<Key, std::unique_ptr<TopicBus>>();
  static std::mutex* mutex = new std::mutex();
  const std::lock_guard lock(*mutex);
  auto& bus = (*buses)[Key{domain, partition, topic_index}];
  if (!bus) bus = std::make_unique<TopicBus>(sample_size, kTopics[topic_index].profile == QosProfile::supervision);
  return *bus;
}

TopicBus::TopicBus(std::size_t sample_size, bool transient_local) : sample_size_(sample_size), transient_local_(transient_local) {}

void TopicBus::publish_matches() noexcept {
  // A writer is alive while it exists; a destroyed writer unmatches (no liveliness loss), as in DDS.
  const auto writers = static_cast<std::int32_t>(writers_.size());
  const auto readers = static_cast<std::int32_t>(readers_.size());
  for (WriterPort* w : writers_) w->counters.matched.store(readers, std::memory_order_relaxed);
  for (ReaderPort* r : readers_) {
    r->counters.matched.store(writers, std::memory_order_relaxed);
    r->counters.alive.store(writers, std::memory_order_relaxed);
  }
}

void TopicBus::attach(WriterPort& w) {
  static std::atomic<std::uint64_t> writers_made{0};
  w.id = {WriterId::Path::memory, 0, writers_made.fetch_add(1, std::memory_order_relaxed) + 1};
  if (transient_local_) w.last = std::make_unique<unsigned char[]>(sample_size_);
  const std::lock_guard lock(mutex_);
  writers_.push_back(&w);
  publish_matches();
}

void TopicBus::detach(WriterPort& w) noexcept {
  const std::lock_guard lock(mutex_);
  std::erase(writers_, &w);
  publish_matches();
}

void TopicBus::attach(ReaderPort& r) {
  const std::lock_guard lock(mutex_);
  readers_.push_back(&r);
  for (WriterPort* w : writers_) {
    if (w->has_last) (void)r.history.push(w->last.get(), w->id);  // transient-local: what a late reader gets
  }
  publish_matches();
}

void TopicBus::detach(ReaderPort& r) noexcept {
  const std::lock_guard lock(mutex_);
  std::erase(readers_, &r);
  publish_matches();
}

WriteResult TopicBus::deliver(WriterPort& from, const void* sample) noexcept {
  bool refused = false;
  {
    const std::lock_guard lock(mutex_);
    if (from.last) {
      std::memcpy(from.last.get(), sample, sample_size_);
      from.has_last = true;
    }
    for (ReaderPort* r : readers_) refused |= !r->history.push(sample, from.id);
    // Notify under the lock: a reader being detached cannot be woken after it is gone.
    for (ReaderPort* r : readers_) r->data.notify_all();
  }
  return refused ? WriteResult::error : WriteResult::ok;
}

std::size_t TopicBus::take(ReaderPort& r, unsigned char* out, WriterId* from, std::size_t n) noexcept {
  const std::lock_guard lock(mutex_);
  return r.history.pop(out, from, n);
}

WaitResult TopicBus::wait(ReaderPort& r, std::chrono::nanoseconds timeout) noexcept {
  std::unique_lock lock(mutex_);
  return r.data.wait_for(lock, timeout, [&] { return !r.history.empty(); }) ? WaitResult::data : WaitResult::timeout;
}

}  // namespace hdrive::transport::detail::memory
