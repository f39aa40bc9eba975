// The deployment file (deploy/*.yaml, docs/deployment.md): one file describes the whole graph,
// and every service reads the whole file, so all of them derive their node configurations from
// the same SimulationConfig that `hdrive simulate` uses: the distribution cannot change the
// control behaviour. Layout:
//
//   transport: {...}                          # common/transport (docs/transport.md)
//   graph: {rate, timing, experiment, duration}
//   services:
//     sim:        {plant, params, substeps, watchdog_periods, realtime}
//     servo:      {controller, current_limit, setpoint_timeout, sample_timeout, realtime}
//     supervisor: {feedback, k0, k1, travel_limit, realtime}
//     logger:     {out, overwrite, realtime}
//     bridge:     {config, realtime}               # hardware bridge (docs/bridge.md)
//     telemetry:  {rate, realtime}                 # decimated stream for remote viewers
//   every service section may also set dds: cyclonedds|fastdds (this process's DDS vendor).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hdrive/runtime/realtime.h"
#include "hdrive/sim/closed_loop.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::service {

enum class Timing {
  realtime,  ///< the plant source paces the loop by the wall clock at `rate`
  lockstep,  ///< the plant source advances only when the command for its sample arrived
};

struct ServiceSettings {
  runtime::RealtimeConfig realtime{};
  std::optional<transport::Vendor> vendor;  ///< services.<name>.dds; overrides transport.dds
};

struct DeploymentConfig {
  std::string path;                         ///< the file it came from
  transport::TransportConfig transport{};
  Timing timing = Timing::realtime;
  sim::SimulationConfig simulation{};       ///< experiment, rate, plant, controller, limits, ...
  std::vector<std::string> services;        ///< services listed, in file order
  std::map<std::string, ServiceSettings> settings;
  // Service-specific values not part of the control behaviour.
  int sample_timeout_periods = 20;          ///< servo/supervisor: samples missing this long = fault
  double lockstep_timeout = 2.0;            ///< [s] longest wait for a peer in lockstep before
                                            ///< treating it as missing
  std::string log_path = "run.db";          ///< logger output
  bool log_overwrite = false;
  std::string bridge_config;                ///< services.bridge.config (resolved path)
  double telemetry_rate = 100.0;            ///< [Hz] services.telemetry.rate
};

/// Known service names (binaries build/bin/hdrive-<name>).
[[nodiscard]] const std::vector<std::string>& known_services();

/// Loads and validates a deployment file. Throws ConfigError / transport::ConfigError naming
/// the file, the key and the problem.
[[nodiscard]] DeploymentConfig load_deployment(const std::string& path);

[[nodiscard]] const char* timing_name(Timing t);

}  // namespace hdrive::service
