// Start-up helpers shared by the services: waiting for peers before the first sample (so no
// early sample is lost and a lockstep run starts deterministically), and who reads what.
#pragma once

#include <chrono>
#include <cstdio>
#include <thread>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hdrive/service/deployment.h"
#include "hdrive/service/service_main.h"

namespace hdrive::service {

/// How many of the listed services read hdrive/measured_state (servo, supervisor, logger, telemetry).
[[nodiscard]] std::int32_t measured_state_readers(const DeploymentConfig& d);
[[nodiscard]] bool lists(const DeploymentConfig& d, const std::string& service);

/// The matches an endpoint on `topic` needs before a lockstep run may start, from who writes and
/// who reads each per-cycle topic (docs/topics.md): a reader one writer when a writer of the
/// topic is listed, a writer every listed reader. 0 for topics outside the loop (supervision,
/// commands), which have nothing to wait for.
[[nodiscard]] std::int32_t expected_matches(const DeploymentConfig& d, std::string_view topic, bool is_writer);

/// The first endpoint of this process short of its expected matches ("" when none): across
/// vendors a writer can match a reader seconds before the reader matches the writer, and what
/// is written meanwhile is lost; a lockstep run must not start before both sides are matched.
[[nodiscard]] std::string unwired_endpoint(const DeploymentConfig& d);

/// Lockstep: keeps this service inactive until every endpoint has its expected matches, then
/// makes it active (the sim starts once every listed service is active). Other timings: makes
/// it active at once. Returns false when a stop was requested first.
bool await_wiring(ServiceContext& ctx);

/// The listed recorders (logger, telemetry) a lockstep sim waits for: each reports on
/// hdrive/logger_progress how far it has taken the fast path.
[[nodiscard]] std::size_t lockstep_recorders(const DeploymentConfig& d);

/// How far (samples) a lockstep sim may run ahead of the slowest recorder (nodes/log_backpressure.h): two
/// less than the fast-path depth, which is both the writers' history (from which a sample lost
/// on UDP is repaired) and the logger's reader queue (iceoryx drops its oldest beyond it). In
/// lockstep every service deepens its histories (run_service), so this is 198 over SHM.
[[nodiscard]] std::uint64_t lockstep_log_window(const DeploymentConfig& d);

/// For the processes that only read the whole fast path (logger, telemetry), and for every
/// service in lockstep, before their participant is created: deep histories let a descheduled
/// reader catch up instead of losing samples. Over shared memory every sample in a reader's history holds an iceoryx chunk, and
/// a subscriber may hold at most 256: 200 samples (0.1 s at 2 kHz) there, 1024 over UDP.
void deepen_histories(DeploymentConfig& d);

/// The listed services a lockstep sim waits for (servo, supervisor, logger, telemetry).
[[nodiscard]] std::vector<std::string> lockstep_peers(const DeploymentConfig& d);

/// Polls `missing()` (what is still awaited, "" once nothing is) every 10 ms, printing it every
/// few seconds. Returns false when a stop was requested first.
template <typename Missing>
bool wait_until_ready(ServiceContext& ctx, Missing missing) {
  using namespace std::chrono;
  auto next_note = steady_clock::now() + seconds(3);
  for (std::string what = missing(); !what.empty(); what = missing()) {
    if (ctx.stop_requested()) return false;
    if (steady_clock::now() > next_note) {
      std::fprintf(stderr, "hdrive-%s: waiting for %s\n", ctx.name.c_str(), what.c_str());
      next_note = steady_clock::now() + seconds(5);
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  return true;
}

/// Waits until `matched()` returns at least `count` (see wait_until_ready).
template <typename Matched>
bool wait_for_peers(ServiceContext& ctx, std::int32_t count, const char* what, Matched matched) {
  return wait_until_ready(ctx, [&]() -> std::string {
    const auto n = matched();
    if (n >= count) return "";
    return std::string(what) + " (" + std::to_string(n) + " of " + std::to_string(count) + " matched)";
  });
}

}  // namespace hdrive::service
