// Typed endpoints on signals messages: a Publisher<T> converts into a loaned wire sample and
// publishes it (zero-copy over SHM), a Subscriber<T> takes wire samples into a fixed buffer and
// converts them. Allocation-free after construction; never throw on the hot path.
// Every endpoint enters the process's EndpointRegistry while it lives, so the status thread
// (StatusReporter) can check its matches and QoS counters without the service doing anything.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string_view>
#include <vector>

#include "hdrive/service/wire.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"

namespace hdrive::service {

/// What the status thread reads of one endpoint: topic, role, QoS profile and DDS counters.
struct EndpointHealth {
  std::string_view topic;
  bool is_writer = false;
  transport::QosProfile profile = transport::QosProfile::fast_path;
  std::int32_t matched = 0;              ///< matched remote readers (writer) or writers (reader)
  std::uint64_t incompatible_qos = 0;    ///< cumulative remote endpoints refused for their QoS
};

/// One line on stderr saying how a fast-path endpoint's samples travelled (iceoryx or DDS), when
/// the endpoint is destroyed: what graph tests and users read to see the fast path was iceoryx.
void report_fast_path(std::string_view topic, const transport::WriterStatus& s);
void report_fast_path(std::string_view topic, const transport::ReaderStatus& s);

/// The live endpoints of this process. add/remove lock (construction and destruction only);
/// the endpoints' counters are atomics, so reading them from the status thread is safe.
class EndpointRegistry {
 public:
  using Probe = EndpointHealth (*)(const void* endpoint) noexcept;
  static EndpointRegistry& instance() {
    static EndpointRegistry registry;
    return registry;
  }
  void add(const void* endpoint, Probe probe) {
    const std::lock_guard lock(mutex_);
    entries_.push_back({endpoint, probe});
  }
  void remove(const void* endpoint) {
    const std::lock_guard lock(mutex_);
    std::erase_if(entries_, [&](const Entry& e) { return e.endpoint == endpoint; });
  }
  /// Calls f(const void* endpoint, const EndpointHealth&) for every live endpoint.
  template <typename F>
  void for_each(F&& f) const {
    const std::lock_guard lock(mutex_);
    for (const Entry& e : entries_) f(e.endpoint, e.probe(e.endpoint));
  }

 private:
  struct Entry {
    const void* endpoint;
    Probe probe;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

template <typename T>
class Publisher {
 public:
  explicit Publisher(transport::Participant& p) : writer_(p) { EndpointRegistry::instance().add(this, &probe); }
  ~Publisher() {
    EndpointRegistry::instance().remove(this);
    if (writer_.topic().profile == transport::QosProfile::fast_path) report_fast_path(writer_.topic().name, writer_.status());
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes msg; false when the middleware refused it (counted in failures()).
  bool publish(const T& msg) noexcept {
    transport::WriteResult r;
    if (auto loan = writer_.loan()) {
      to_wire(msg, *loan);
      r = writer_.publish(std::move(loan));
    } else {
      Wire<T> w{};
      to_wire(msg, w);
      r = writer_.write(w);
    }
    if (r != transport::WriteResult::ok) ++failures_;
    return r == transport::WriteResult::ok;
  }
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  [[nodiscard]] transport::Writer<Wire<T>>& writer() noexcept { return writer_; }

 private:
  static EndpointHealth probe(const void* self) noexcept {
    const transport::WriterStatus s = static_cast<const Publisher*>(self)->writer_.status();
    const transport::TopicInfo& info = transport::topic_info<Wire<T>>();
    return {info.name, true, info.profile, s.matched_readers, s.incompatible_qos};
  }
  transport::Writer<Wire<T>> writer_;
  std::uint64_t failures_ = 0;
};

template <typename T>
class Subscriber {
 public:
  static constexpr std::size_t kBatch = 64;
  explicit Subscriber(transport::Participant& p) : reader_(p) { EndpointRegistry::instance().add(this, &probe); }
  ~Subscriber() {
    EndpointRegistry::instance().remove(this);
    if (reader_.topic().profile == transport::QosProfile::fast_path) report_fast_path(reader_.topic().name, reader_.status());
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Waits up to `timeout` for data.
  [[nodiscard]] bool wait(std::chrono::nanoseconds timeout) noexcept {
    return reader_.wait_for_data(timeout) == transport::WaitResult::data;
  }
  /// Takes every pending sample, calling f(const T&) for each, oldest first; returns the count.
  template <typename F>
  std::size_t take_each(F&& f) noexcept {
    std::size_t total = 0;
    for (;;) {
      const std::size_t n = reader_.take(std::span<Wire<T>>(buffer_));
      for (std::size_t i = 0; i < n; ++i) {
        from_wire(buffer_[i], msg_);
        f(static_cast<const T&>(msg_));
      }
      total += n;
      if (n < buffer_.size()) return total;
    }
  }
  /// As take_each, calling f(const T&, const transport::WriterId&) with each sample's writer.
  template <typename F>
  std::size_t take_each_from(F&& f) noexcept {
    std::size_t total = 0;
    for (;;) {
      const std::size_t n = reader_.take(std::span<Wire<T>>(buffer_), std::span<transport::WriterId>(from_));
      for (std::size_t i = 0; i < n; ++i) {
        from_wire(buffer_[i], msg_);
        f(static_cast<const T&>(msg_), static_cast<const transport::WriterId&>(from_[i]));
      }
      total += n;
      if (n < buffer_.size()) return total;
    }
  }
  /// Takes every pending sample and keeps the newest in `out`; false when there was none.
  bool take_latest(T& out) noexcept {
    return take_each([&](const T& m) { out = m; }) > 0;
  }
  [[nodiscard]] transport::Reader<Wire<T>>& reader() noexcept { return reader_; }

 private:
  static EndpointHealth probe(const void* self) noexcept {
    const transport::ReaderStatus s = static_cast<const Subscriber*>(self)->reader_.status();
    const transport::TopicInfo& info = transport::topic_info<Wire<T>>();
    return {info.name, false, info.profile, s.matched_writers, s.incompatible_qos};
  }
  transport::Reader<Wire<T>> reader_;
  std::array<Wire<T>, kBatch> buffer_{};
  std::array<transport::WriterId, kBatch> from_{};
  T msg_{};
};

}  // namespace hdrive::service
