#pragma once
// The iceoryx fast path (docs/transport.md, "Fast path"): fast-path topics between processes on
// one host go through raw iceoryx 2.0 publishers and subscribers, each reader sleeping on its own
// iceoryx WaitSet, so a publisher's notification wakes the loop directly (no middleware thread in
// between). DDS keeps discovery, the other profiles and every reader that is not on this iceoryx
// domain (remote hosts, third-party tools); iox_fast_path.h joins the two per endpoint.
//
// Isolation: a graph's domain id and partition are part of each service description, so graphs
// on different domains or partitions never see each other's samples, as in DDS.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hdrive/transport/status.h"
#include "hdrive/transport/transport_config.h"
#include "iceoryx_posh/popo/untyped_publisher.hpp"
#include "iceoryx_posh/popo/untyped_subscriber.hpp"
#include "iceoryx_posh/popo/user_trigger.hpp"
#include "iceoryx_posh/popo/wait_set.hpp"

namespace hdrive::transport::detail::iox_path {

/// Identity of the iceoryx domain this process can reach: boot id plus the device and inode of
/// RouDi's socket (a private /tmp in another mount namespace has another RouDi and another
/// inode). Announced in DDS USER_DATA so peers can tell which endpoints share our RouDi.
std::string local_token(const std::string& roudi_socket);

/// The USER_DATA prefix of an hdrive endpoint that reads/writes fast-path topics over iceoryx.
inline constexpr std::string_view kTokenPrefix = "hdrive-iox/";

/// Registers this process with RouDi once (the first call names it and sets iceoryx's log level,
/// transport.shm_log_level; iceoryx 2.0 allows one runtime per process).
void ensure_runtime(const std::string& log_level);

/// The service description of kTopics[topic_index] on this configuration's domain and partition.
/// Throws TransportError when the partition is too long for an iceoryx id.
iox::capro::ServiceDescription service_of(const TransportConfig& config, std::size_t topic_index);

/// Publisher of one fast-path topic. Loans are iceoryx chunks (zero-copy); at most 8 outstanding.
class Publisher {
 public:
  Publisher(const TransportConfig& config, std::size_t topic_index, std::size_t sample_size);
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// A chunk for one sample, or nullptr when none is free.
  void* loan() noexcept;
  /// Delivers a loaned chunk to every subscriber; the chunk must not be touched afterwards.
  void publish(void* chunk) noexcept;
  /// Returns a loaned chunk unpublished.
  void release(void* chunk) noexcept;
  bool has_subscribers() const noexcept { return pub_.hasSubscribers(); }

 private:
  std::uint32_t sample_size_;
  iox::popo::UntypedPublisher pub_;
};

/// Subscriber of one fast-path topic with the WaitSet its reader's loop sleeps on. wake() may be
/// called from any thread (the DDS side calls it when a sample from a remote writer arrived).
class Subscriber {
 public:
  Subscriber(const TransportConfig& config, std::size_t topic_index, std::size_t sample_size, std::size_t depth);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Copies up to `capacity` samples, oldest first, into `out` (sample_size apart), and their
  /// publishers' port ids into `from` when not null, and returns every chunk at once; the count
  /// is returned.
  std::size_t take(void* out, WriterId* from, std::size_t capacity) noexcept;
  bool has_data() const noexcept { return sub_.hasData(); }
  /// Sleeps until a sample arrives, wake() is called, or `timeout` passes.
  WaitResult wait(std::chrono::nanoseconds timeout) noexcept;
  void wake() noexcept { trigger_.trigger(); }
  /// Samples lost because the queue overflowed (the reader fell behind by more than its depth).
  std::uint64_t lost() const noexcept { return lost_; }

 private:
  std::size_t sample_size_;
  iox::popo::UntypedSubscriber sub_;
  iox::popo::UserTrigger trigger_;
  iox::popo::WaitSet<> waitset_;
  std::uint64_t lost_ = 0;
};

/// History a fast-path publisher keeps for subscribers that connect after it published: RouDi
/// connects a subscriber asynchronously, after DDS has already matched the endpoints, and a
/// lockstep graph must not lose its first samples to that race. Within iceoryx's maximum (16).
inline constexpr std::uint64_t kPublisherHistory = 8;

}  // namespace hdrive::transport::detail::iox_path
