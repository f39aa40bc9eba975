// A service's real loop (run_servo, run_supervisor, ...) in its own thread over the in-memory
// transport backend, and the test's side of the graph: the helpers the loop tests share.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "hdrive/runtime/stop_signal.h"
#include "hdrive/service/service_main.h"
#include "hdrive/service/wire.h"
#include "hdrive/transport/reader.h"
#include "hdrive/transport/writer.h"

namespace hdrive::test {

/// The context a service's main would build, on deployment `d` (its transport: memory).
inline void init_context(service::ServiceContext& ctx, const std::string& name, const service::DeploymentConfig& d) {
  runtime::clear_stop_request();
  ctx.name = name;
  ctx.deployment = d;
  ctx.participant = std::make_unique<transport::Participant>(ctx.deployment.transport);
  ctx.status = std::make_unique<service::StatusReporter>(*ctx.participant, name);
}

/// Runs `loop(ctx)` on its own thread until stop(), which returns the loop's exit code.
class LoopThread {
 public:
  LoopThread(service::ServiceContext& ctx, std::function<int(service::ServiceContext&)> loop)
      : thread_([this, &ctx, loop = std::move(loop)] { exit_code_ = loop(ctx); }) {}
  ~LoopThread() {
    if (thread_.joinable()) (void)stop();
  }
  int stop() {
    runtime::request_stop();
    thread_.join();
    runtime::clear_stop_request();
    return exit_code_;
  }

 private:
  int exit_code_ = -1;
  std::thread thread_;
};

/// The next sample on `r`; empty after `limit` (bounds a hang, asserts no timing).
template <typename T>
std::optional<T> next(transport::Reader<service::Wire<T>>& r,
                      std::chrono::nanoseconds limit = std::chrono::seconds(10)) {
  std::array<service::Wire<T>, 1> buf{};
  const auto end = std::chrono::steady_clock::now() + limit;
  for (;;) {
    if (r.take(buf) == 1) {
      T msg;
      service::from_wire(buf[0], msg);
      return msg;
    }
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    (void)r.wait_for_data(std::chrono::milliseconds(100));
  }
}

template <typename T>
void send(transport::Writer<service::Wire<T>>& w, const T& msg) {
  service::Wire<T> wire{};
  service::to_wire(msg, wire);
  ASSERT_EQ(w.write(wire), transport::WriteResult::ok);
}

}  // namespace hdrive::test
