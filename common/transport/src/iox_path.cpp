// The iceoryx fast path: raw publishers and subscribers, one WaitSet per reader (iox_path.h).

#include "iox_path.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <mutex>

#include "hdrive/transport/participant.h"
#include "hdrive/transport/topics.h"
#include "iceoryx_hoofs/log/logmanager.hpp"
#include "iceoryx_posh/runtime/posh_runtime.hpp"

namespace hdrive::transport::detail::iox_path {

std::string local_token(const std::string& roudi_socket) {
  std::string boot;
  std::ifstream("/proc/sys/kernel/random/boot_id") >> boot;
  struct stat st {};
  if (::stat(roudi_socket.c_str(), &st) != 0) return {};
  return std::string(kTokenPrefix) + boot + "/" + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

namespace {

iox::log::LogLevel log_level_of(const std::string& name) {
  using L = iox::log::LogLevel;
  if (name == "off") return L::kOff;
  if (name == "fatal") return L::kFatal;
  if (name == "error") return L::kError;
  if (name == "info") return L::kInfo;
  if (name == "debug") return L::kDebug;
  if (name == "verbose") return L::kVerbose;
  return L::kWarn;
}

}  // namespace

void ensure_runtime(const std::string& log_level) {
  static std::once_flag once;
  std::call_once(once, [&] {
    iox::log::LogManager::GetLogManager().SetDefaultLogLevel(log_level_of(log_level), iox::log::LogLevelOutput::kHideLogLevel);
    std::string comm;
    std::ifstream("/proc/self/comm") >> comm;
    const std::string name = comm + "-" + std::to_string(::getpid());
    iox::runtime::PoshRuntime::initRuntime(iox::RuntimeName_t(iox::cxx::TruncateToCapacity, name.c_str()));
  });
}

iox::capro::ServiceDescription service_of(const TransportConfig& config, std::size_t topic_index) {
  // "hdrive" / "d<domain>/<partition>" / topic name without the "hdrive/" prefix.
  const std::string instance = "d" + std::to_string(config.domain) + "/" + config.partition;
  if (instance.size() > iox::capro::IdString_t::capacity())
    throw TransportError("transport.partition '" + config.partition + "' is too long for the iceoryx fast path (at most " +
                         std::to_string(iox::capro::IdString_t::capacity() - 6) + " characters)");
  std::string_view event = kTopics[topic_index].name;
  if (event.rfind("hdrive/", 0) == 0) event.remove_prefix(7);
  return {iox::capro::IdString_t("hdrive"), iox::capro::IdString_t(iox::cxx::TruncateToCapacity, instance.c_str()),
          iox::capro::IdString_t(iox::cxx::TruncateToCapacity, std::string(event).c_str())};
}

namespace {

iox::popo::PublisherOptions publisher_options() {
  iox::popo::PublisherOptions o;
  o.historyCapacity = kPublisherHistory;
  // Keep-last semantics as in DDS: a slow subscriber loses its oldest samples, the loop never blocks.
  o.subscriberTooSlowPolicy = iox::popo::ConsumerTooSlowPolicy::DISCARD_OLDEST_DATA;
  return o;
}

iox::popo::SubscriberOptions subscriber_options(std::size_t depth) {
  iox::popo::SubscriberOptions o;
  const std::uint64_t max = iox::popo::SubscriberChunkQueueData_t::MAX_CAPACITY;
  o.queueCapacity = depth < 1 ? 1 : (depth > max ? max : depth);
  o.historyRequest = kPublisherHistory;
  o.queueFullPolicy = iox::popo::QueueFullPolicy::DISCARD_OLDEST_DATA;
  return o;
}

}  // namespace

Publisher::Publisher(const TransportConfig& config, std::size_t topic_index, std::size_t sample_size)
    : sample_size_(static_cast<std::uint32_t>(sample_size)), pub_(service_of(config, topic_index), publisher_options()) {}

void* Publisher::loan() noexcept {
  void* chunk = nullptr;
  pub_.loan(sample_size_, alignof(std::max_align_t)).and_then([&](void* p) { chunk = p; });
  return chunk;
}

void Publisher::publish(void* chunk) noexcept { pub_.publish(chunk); }

void Publisher::release(void* chunk) noexcept { pub_.release(chunk); }

Subscriber::Subscriber(const TransportConfig& config, std::size_t topic_index, std::size_t sample_size, std::size_t depth)
    : sample_size_(sample_size), sub_(service_of(config, topic_index), subscriber_options(depth)) {
  bool ok = true;
  waitset_.attachState(sub_, iox::popo::SubscriberState::HAS_DATA).or_else([&](auto) { ok = false; });
  waitset_.attachEvent(trigger_).or_else([&](auto) { ok = false; });
  if (!ok) throw TransportError("iceoryx: cannot attach the reader of " + std::string(kTopics[topic_index].name) + " to its WaitSet");
}

Subscriber::~Subscriber() {
  waitset_.detachEvent(trigger_);
  waitset_.detachState(sub_, iox::popo::SubscriberState::HAS_DATA);
}

std::size_t Subscriber::take(void* out, WriterId* from, std::size_t capacity) noexcept {
  auto* base = static_cast<unsigned char*>(out);
  std::size_t n = 0;
  while (n < capacity) {
    const void* chunk = nullptr;
    sub_.take().and_then([&](const void* p) { chunk = p; });
    if (chunk == nullptr) break;
    std::memcpy(base + n * sample_size_, chunk, sample_size_);
    if (from != nullptr) {
      const auto origin = iox::mepoo::ChunkHeader::fromUserPayload(chunk)->originId();
      from[n] = {WriterId::Path::iceoryx, 0, static_cast<std::uint64_t>(origin)};
    }
    sub_.release(chunk);
    ++n;
  }
  if (sub_.hasMissedData()) ++lost_;
  return n;
}

WaitResult Subscriber::wait(std::chrono::nanoseconds timeout) noexcept {
  // The WaitSet can wake with nothing to report (a notification for a sample that an earlier
  // take already consumed), so only the deadline ends the wait: returning early would make a
  // loop believe its sample is missing.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (sub_.hasData()) return WaitResult::data;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return WaitResult::timeout;
    const auto woken = waitset_.timedWait(iox::units::Duration::fromNanoseconds(static_cast<unsigned long long>(left.count())));
    for (const auto* n : woken) {
      if (n->doesOriginateFrom(&trigger_)) return WaitResult::data;  // the DDS side has samples
    }
  }
}

}  // namespace hdrive::transport::detail::iox_path
