// Typed endpoints on signals messages: a Publisher<T> converts into a loaned wire sample and
// publishes it (zero-copy over SHM), a Subscriber<T> takes wire samples into a fixed buffer and
// converts them. Allocation-free after construction; never throw on the hot path.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <optional>

#include "hdrive/service/wire.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"

namespace hdrive::service {

template <typename T>
class Publisher {
 public:
  explicit Publisher(transport::Participant& p) : writer_(p) {}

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
  transport::Writer<Wire<T>> writer_;
  std::uint64_t failures_ = 0;
};

template <typename T>
class Subscriber {
 public:
  static constexpr std::size_t kBatch = 64;
  explicit Subscriber(transport::Participant& p) : reader_(p) {}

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
  /// Takes every pending sample and keeps the newest in `out`; false when there was none.
  bool take_latest(T& out) noexcept {
    return take_each([&](const T& m) { out = m; }) > 0;
  }
  [[nodiscard]] transport::Reader<Wire<T>>& reader() noexcept { return reader_; }

 private:
  transport::Reader<Wire<T>> reader_;
  std::array<Wire<T>, kBatch> buffer_{};
  T msg_{};
};

}  // namespace hdrive::service
