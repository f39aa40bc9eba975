// Start-up helpers shared by the services: waiting for peers before the first sample (so no
// early sample is lost and a lockstep run starts deterministically), and who reads what.
#pragma once

#include <chrono>
#include <cstdio>
#include <thread>
#include <cstdint>
#include <string>

#include "hdrive/service/deployment.h"
#include "hdrive/service/service_main.h"

namespace hdrive::service {

/// How many of the listed services read hdrive/measured_state (servo, supervisor, logger, telemetry).
[[nodiscard]] std::int32_t measured_state_readers(const DeploymentConfig& d);
[[nodiscard]] bool lists(const DeploymentConfig& d, const std::string& service);

/// Polls `matched()` until it returns at least `count`, printing what it waits for every few
/// seconds. Returns false when a stop was requested first.
template <typename Matched>
bool wait_for_peers(ServiceContext& ctx, std::int32_t count, const char* what, Matched matched) {
  using namespace std::chrono;
  auto next_note = steady_clock::now() + seconds(3);
  while (matched() < count) {
    if (ctx.stop_requested()) return false;
    if (steady_clock::now() > next_note) {
      std::fprintf(stderr, "hdrive-%s: waiting for %s (%d of %d matched)\n", ctx.name.c_str(), what,
                   static_cast<int>(matched()), static_cast<int>(count));
      next_note = steady_clock::now() + seconds(5);
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  return true;
}

}  // namespace hdrive::service
