// Lockstep pacing by the recorders (logger, hdrive-telemetry), for a plant source (hdrive-sim, the
// bench plant): the waiting half of nodes::LogBackpressure, on the hdrive/logger_progress reader.
#pragma once

#include <chrono>
#include <cstdint>

#include "hdrive/nodes/log_backpressure.h"
#include "hdrive/service/endpoints.h"
#include "hdrive/signals/messages.h"

namespace hdrive::service {

/// Takes the recorders' progress until `caught_up()`. False when it did not catch up within
/// `timeout` [s] (the caller then stops waiting for the recorders and says so).
template <typename CaughtUp>
bool wait_for_logger(Subscriber<signals::LoggerProgress>& progress, nodes::LogBackpressure& bp, CaughtUp caught_up,
                     double timeout) {
  using namespace std::chrono;
  const auto deadline = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(timeout));
  // Recorders are told apart by their writer.
  auto take = [&] {
    progress.take_each_from([&](const signals::LoggerProgress& p, const transport::WriterId& w) {
      bp.on_progress(p, w.hi ^ (w.lo * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(w.path));
    });
  };
  take();
  while (!caught_up()) {
    const auto left = deadline - steady_clock::now();
    if (left <= nanoseconds(0)) return false;
    if (progress.wait(duration_cast<nanoseconds>(left))) take();
  }
  return true;
}

}  // namespace hdrive::service
