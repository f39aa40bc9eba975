#include "hdrive/service/graph_wiring.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hdrive/service/endpoints.h"
#include "hdrive/service/status_reporter.h"

namespace hdrive::service {
namespace {

/// Who writes and who reads each per-cycle topic.
struct Wiring {
  std::string_view topic;
  std::array<const char*, 2> writers;
  std::array<const char*, 4> readers;
};

constexpr std::array<Wiring, 9> kWiring{{
    {"hdrive/measured_state", {"sim", "bridge"}, {"servo", "supervisor", "logger", "telemetry"}},
    {"hdrive/plant_truth", {"sim", nullptr}, {"logger", nullptr, nullptr, nullptr}},
    {"hdrive/current_command", {"servo", nullptr}, {"sim", "bridge", "logger", nullptr}},
    {"hdrive/servo_setpoint", {"supervisor", nullptr}, {"servo", "logger", nullptr, nullptr}},
    {"hdrive/servo_telemetry", {"servo", nullptr}, {"logger", "telemetry", nullptr, nullptr}},
    {"hdrive/supervisor_telemetry", {"supervisor", nullptr}, {"logger", "telemetry", nullptr, nullptr}},
    {"hdrive/telemetry", {"telemetry", nullptr}, {"logger", nullptr, nullptr, nullptr}},
    {"hdrive/logger_progress", {"logger", "telemetry"}, {"sim", nullptr, nullptr, nullptr}},
    // Waited for only with a schedule (graph.set_at): its changes must reach the log.
    {"hdrive/parameter_change", {"servo", "supervisor"}, {"logger", nullptr, nullptr, nullptr}},
}};

template <std::size_t N>
std::int32_t listed(const DeploymentConfig& d, const std::array<const char*, N>& names) {
  std::int32_t n = 0;
  for (const char* s : names) n += s != nullptr && lists(d, s) ? 1 : 0;
  return n;
}

}  // namespace

bool lists(const DeploymentConfig& d, const std::string& service) {
  return std::find(d.services.begin(), d.services.end(), service) != d.services.end();
}

std::int32_t measured_state_readers(const DeploymentConfig& d) {
  return expected_matches(d, "hdrive/measured_state", true);
}

std::int32_t expected_matches(const DeploymentConfig& d, std::string_view topic, bool is_writer) {
  if (topic == "hdrive/parameter_change" && d.simulation.schedule.empty()) return 0;
  for (const Wiring& w : kWiring) {
    if (w.topic != topic) continue;
    if (is_writer) return listed(d, w.readers);
    return listed(d, w.writers) > 0 ? 1 : 0;
  }
  return 0;
}

std::string unwired_endpoint(const DeploymentConfig& d) {
  std::string missing;
  EndpointRegistry::instance().for_each([&](const void*, const EndpointHealth& h) {
    const std::int32_t want = expected_matches(d, h.topic, h.is_writer);
    if (missing.empty() && h.matched < want) {
      missing = std::string(h.topic) + (h.is_writer ? " (writer: " : " (reader: ") + std::to_string(h.matched) + " of " +
                std::to_string(want) + " matched)";
    }
  });
  return missing;
}

bool await_wiring(ServiceContext& ctx) {
  if (ctx.deployment.timing == Timing::lockstep) {
    ctx.status->set_lifecycle(signals::Lifecycle::inactive);
    if (!wait_until_ready(ctx, [&] { return unwired_endpoint(ctx.deployment); })) return false;
  }
  ctx.status->set_lifecycle(signals::Lifecycle::active);
  return true;
}

std::vector<std::string> lockstep_peers(const DeploymentConfig& d) {
  std::vector<std::string> peers;
  for (const char* s : kWiring[0].readers)  // the readers of hdrive/measured_state
    if (s != nullptr && lists(d, s)) peers.emplace_back(s);
  return peers;
}

void deepen_histories(DeploymentConfig& d) {
  transport::TransportConfig& c = d.transport;
  c.qos.fast_path_depth = c.qos.telemetry_depth = c.shm == transport::ShmMode::off ? 1024 : 200;
}

std::size_t lockstep_recorders(const DeploymentConfig& d) {
  for (const Wiring& w : kWiring)
    if (w.topic == "hdrive/logger_progress") return static_cast<std::size_t>(listed(d, w.writers));
  return 0;
}

std::uint64_t lockstep_log_window(const DeploymentConfig& d) {
  return static_cast<std::uint64_t>(std::max(1, d.transport.qos.fast_path_depth - 2));
}

}  // namespace hdrive::service
