// The deployment file (deploy/*.yaml, docs/deployment.md): one file describes the whole graph,
// and every service reads the whole file, so all of them derive their node configurations from
// the same SimulationConfig that `hdrive simulate` uses: the distribution cannot change the
// control behaviour. Layout:
//
//   transport: {...}                          # common/transport (docs/transport.md)
//   graph: {rate, timing, experiment, duration, set_at}   # set_at: ["K:SERVICE.NAME=VALUE", ...] (docs/parameters.md)
//   services:
//     sim:        {plant, params, substeps, watchdog_periods, realtime}
//     servo:      {controller, current_limit, setpoint_timeout, sample_timeout, realtime}
//     supervisor: {feedback, k0, k1, travel_limit, sample_timeout, realtime}
//     logger:     {out, overwrite, realtime}
//     bridge:     {config, realtime}               # hardware bridge (docs/bridge.md)
//     telemetry:  {rate, realtime}                 # decimated stream for remote viewers
//     dashboard:  {bind, port, token | token_file, read_only, client_queue, client_sndbuf,
//                  history, ack_timeout, web}      # hdrive dashboard (docs/dashboard.md); no realtime
//   every service section may also set dds: cyclonedds|fastdds (this process's DDS vendor) and
//   host: NAME (where it runs, one of hosts:).
//   hosts:                                     # optional; absent = everything on this machine
//     NAME: {address, interface, shm, roudi}   # address feeds the peer list when multicast is off
//   graph.fast_path: host|network              # may the servo run away from its plant source?
// Placement rules (checked at load, docs/deployment.md "Validation"): every service on a known
// host; the servo on its plant source's host unless graph.fast_path is network; sim and bridge
// (both plant sources) together only on the same host; shm: on only where a RouDi is provided.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hdrive/runtime/realtime.h"
#include "hdrive/nodes/simulation_config.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::service {

enum class Timing {
  realtime,  ///< the plant source paces the loop by the wall clock at `rate`
  lockstep,  ///< the plant source advances only when the command for its sample arrived
};

/// Who provides iceoryx's RouDi on a host (hosts.NAME.roudi).
enum class RoudiProvider {
  launch,  ///< `hdrive launch` starts one when none runs (default)
  system,  ///< a system service (deploy/systemd/iox-roudi.service) must already run
  none,    ///< no RouDi: shared memory is off for every process on that host
};

struct HostSettings {
  std::string name;
  std::string address;                    ///< hosts.NAME.address: IP or name others reach it by
  std::string network_interface;          ///< hosts.NAME.interface: overrides transport.interface
  std::optional<transport::ShmMode> shm;  ///< hosts.NAME.shm: overrides transport.shm
  RoudiProvider roudi = RoudiProvider::launch;
};

struct ServiceSettings {
  runtime::RealtimeConfig realtime{};
  std::optional<transport::Vendor> vendor;  ///< services.<name>.dds; overrides transport.dds
  std::string host;                         ///< services.<name>.host ("" when hosts: is absent)
};

/// services.dashboard: `hdrive dashboard --config FILE` (hdrive launch starts it so). The same
/// options as the subcommand's flags, the same defaults and the same refusal: off loopback
/// without a token is a configuration error.
struct DashboardSettings {
  std::string bind = "127.0.0.1";
  int port = 8080;             ///< 0: any free port (printed)
  std::string token;           ///< services.dashboard.token, or the contents of token_file
  bool read_only = false;
  int client_queue = 256;      ///< messages queued per client before new ones are dropped
  int client_sndbuf = 0;       ///< [bytes] SO_SNDBUF of each WebSocket (0: the system's)
  double history = 30.0;       ///< [s] telemetry a newly opened page gets at once
  double ack_timeout = 5.0;    ///< [s] wait for the supervisor's ack of a command
  std::string web;             ///< the page's files ("": the source tree's services/hdrive/dashboard)
};

struct DeploymentConfig {
  std::string path;                         ///< the file it came from
  transport::TransportConfig transport{};
  Timing timing = Timing::realtime;
  nodes::SimulationConfig simulation{};       ///< experiment, rate, plant, controller, limits, ...
  std::vector<std::string> services;        ///< services listed, in file order
  std::map<std::string, ServiceSettings> settings;
  std::vector<HostSettings> hosts;          ///< hosts:, in file order; empty = one machine
  bool fast_path_network = false;           ///< graph.fast_path: network
  // Service-specific values not part of the control behaviour.
  int sample_timeout_periods = 20;          ///< servo (and supervisor): samples missing this long = fault
  /// The supervisor's own (services.supervisor.sample_timeout); 0: sample_timeout_periods. A
  /// supervisor on another host may wait longer: the servo beside the plant makes the currents
  /// safe within its own timeout, so a short network stall is not yet a dead plant source.
  int supervisor_sample_timeout_periods = 0;
  double lockstep_timeout = 2.0;            ///< [s] longest wait for a peer in lockstep before
                                            ///< treating it as missing
  std::string log_path = "run.db";          ///< logger output
  bool log_overwrite = false;
  std::string launch_note;                   ///< set by hdrive launch for a restarted logger (_meta launch_note)
  std::string bridge_config;                ///< services.bridge.config (resolved path)
  double telemetry_rate = 100.0;            ///< [Hz] services.telemetry.rate
  DashboardSettings dashboard{};            ///< services.dashboard
};

/// Known service names (binaries build/bin/hdrive-<name>; DDS Security service identities).
[[nodiscard]] const std::vector<std::string>& known_services();

/// The services: sections that are no hdrive-<name> binary but an hdrive subcommand run with
/// --config FILE ("dashboard"): an operator tool outside the control path, with an operator's
/// DDS identity (viewer when read-only), not a service's.
[[nodiscard]] const std::vector<std::string>& tool_services();
[[nodiscard]] bool is_tool_service(const std::string& name);

/// "localhost", 127.0.0.0/8 or ::1: reachable from this host only. The dashboard's rule.
[[nodiscard]] bool is_loopback_address(const std::string& address);

/// Loads and validates a deployment file. Throws ConfigError / transport::ConfigError naming
/// the file, the key and the problem.
[[nodiscard]] DeploymentConfig load_deployment(const std::string& path);

[[nodiscard]] const char* timing_name(Timing t);

/// The host entry named `name`, or nullptr.
[[nodiscard]] const HostSettings* find_host(const DeploymentConfig& d, const std::string& name);

/// The services placed on `host` in file order; all services when `host` is "" (one machine runs
/// the whole file). Throws ConfigError naming the file when `host` is not one of hosts:.
[[nodiscard]] std::vector<std::string> services_on(const DeploymentConfig& d, const std::string& host);

/// Whether shared memory can be used by processes on `host` ("" = the one machine): the
/// effective shm mode after hosts.NAME.shm and hosts.NAME.roudi: none.
[[nodiscard]] transport::ShmMode shm_on_host(const DeploymentConfig& d, const std::string& host);

/// The transport settings of one service process, before environment and flags: the file's
/// transport section, then services.<name>.dds, then its host's interface and shm, and, with
/// multicast off, no transport.peers and no transport.discovery_server, the peer list made of
/// every host's address. The dashboard's: UDP (shm off, as every operator tool: no iceoryx ports
/// beside the loops' publishers) and, with DDS Security, the identity operator (viewer read-only).
[[nodiscard]] transport::TransportConfig transport_for(const DeploymentConfig& d, const std::string& service);

}  // namespace hdrive::service
