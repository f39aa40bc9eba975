#pragma once
// Transport configuration: the `transport:` section of a YAML file, environment overrides
// (HDRIVE_*) and command-line flags (--domain N, ..., options of the program's cli::ArgParser).
// Keys, defaults and precedence (file < environment < flags): docs/transport.md. Errors are ConfigError exceptions
// naming the source (file, variable or flag), the key and what is wrong; they are raised at
// start-up only.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hdrive/config/error.h"
#include "hdrive/config/reader.h"
#include "hdrive/transport/qos_profile.h"

namespace YAML {
class Node;
}
namespace hdrive::cli {
class ArgParser;
}

namespace hdrive::transport {

/// A configuration error: "<source>: <key>: <problem>" (hdrive's one configuration error).
using ConfigError = config::Error;

/// Whether to use iceoryx shared memory: on (RouDi required, fail fast without it), off, or
/// auto (use it when RouDi runs, otherwise say so on stderr and use UDP only).
enum class ShmMode : std::uint8_t { off, on, automatic };

std::string_view shm_mode_name(ShmMode m) noexcept;

/// Backend behind a Participant (chosen per participant at run time): a DDS implementation, or
/// `memory`, the in-process backend for unit tests of the service loops (delivers only between
/// the participants of one process on the same domain and partition; shm is ignored; service
/// processes refuse it, docs/transport.md "In-memory backend").
enum class Vendor : std::uint8_t { cyclonedds, fastdds, memory };

/// "cyclonedds", "fastdds" or "memory" (the spelling of the `dds:` key, HDRIVE_DDS and --dds).
std::string_view vendor_name(Vendor v) noexcept;

/// `transport.security`: DDS Security from the files `hdrive security init` writes (docs/security.md).
/// Off while `dir` is empty.
struct SecurityConfig {
  std::string dir;       ///< the folder `hdrive security init` wrote
  std::string identity;  ///< the identity's subfolder of `dir`; services default to their name
  /// Set by a deployment file: its one vendor. DDS Security does not interoperate between Cyclone
  /// DDS and Fast DDS, so a participant of the other vendor is refused (validate()).
  std::optional<Vendor> single_vendor;
  [[nodiscard]] bool enabled() const noexcept { return !dir.empty(); }
};

/// The highest domain id of a secured participant: Cyclone DDS's access-control parser refuses
/// governance and permissions documents naming a larger one.
inline constexpr std::uint32_t kMaxSecureDomain = 230;

/// Why a secured deployment must be single-vendor (in the errors refusing a mixed one).
inline constexpr std::string_view kSecurityVendorReason =
    "DDS Security between Cyclone DDS and Fast DDS does not interoperate (authentication fails both ways: "
    "cyclonedds#1547, Fast-DDS#3802): a secured deployment uses one DDS vendor for every service and tool";

struct TransportConfig {
  std::uint32_t domain = 0;             ///< DDS domain id, 0..232 (UDP port range)
  std::string partition;                ///< DDS partition of every reader/writer; "" = default
  std::string network_interface;        ///< interface name or IP address; "" = Cyclone's choice
  bool multicast = true;                ///< SPDP/data multicast; false = unicast discovery via peers
  std::vector<std::string> peers;       ///< unicast discovery peers (host names or addresses)
  ShmMode shm = ShmMode::automatic;
  std::string roudi_socket = "/tmp/roudi";        ///< RouDi's unix socket (iceoryx 2.0 default)
  std::string roudi_config = "deploy/roudi.toml"; ///< named in the "start RouDi" message only
  std::string shm_log_level = "warn";             ///< iceoryx log level inside Cyclone
  QosSettings qos;
  Vendor vendor = Vendor::cyclonedds;   ///< `dds:` cyclonedds | fastdds | memory
  /// Fast DDS only: "ADDR:PORT" of a Fast DDS Discovery Server this participant is a client of
  /// ("" = none; simple discovery through multicast/peers). Cyclone cannot be such a client.
  std::string discovery_server;
  SecurityConfig security;              ///< `security: {dir, identity}`; off by default
};

/// The keys of the `transport:` section (the reader's table; docs/transport.md prints it).
[[nodiscard]] config::Table transport_keys() noexcept;

/// Reads the `transport:` section of YAML file `path`. Throws ConfigError on a missing or
/// unparsable file, a missing section, unknown keys, wrong types or out-of-range values.
TransportConfig load_transport_config(const std::string& path);

/// Parses a `transport:` node (from a larger service file); `source` names it in errors.
TransportConfig parse_transport_section(const YAML::Node& transport, const std::string& source,
                                        TransportConfig base = {});

/// Applies HDRIVE_DOMAIN, HDRIVE_PARTITION, HDRIVE_INTERFACE, HDRIVE_PEERS (comma list),
/// HDRIVE_MULTICAST (on|off), HDRIVE_SHM (on|off|auto), HDRIVE_ROUDI_SOCKET, HDRIVE_DDS
/// (cyclonedds|fastdds|memory), HDRIVE_DISCOVERY_SERVER (ADDR:PORT), HDRIVE_SECURITY_DIR,
/// HDRIVE_SECURITY_IDENTITY when set.
void apply_transport_environment(TransportConfig& config);

/// The transport flags of one command line (--domain N, --partition P, --interface I, --peer A
/// (repeatable), --multicast on|off, --shm on|off|auto, --roudi-socket PATH, --dds
/// cyclonedds|fastdds|memory, --discovery-server ADDR:PORT, --security-dir DIR, --identity NAME,
/// and for tools --transport-config FILE): add_transport_flags registers them on the program's
/// cli::ArgParser, which checks each value as it parses; apply() lays them over a configuration
/// read from a file and the environment (precedence file < environment < flags).
struct TransportFlags {
  /// --transport-config FILE, when registered ("" = HDRIVE_TRANSPORT_CONFIG, or no file).
  std::string config_file;
  /// Every transport flag given, ("--domain", "3"), in command-line order.
  std::vector<std::pair<std::string, std::string>> given;

  /// Whether `flag` ("--shm") was given.
  [[nodiscard]] bool has(std::string_view flag) const noexcept;
  /// The flags as arguments again, to pass on to child processes (hdrive launch, demo).
  [[nodiscard]] std::vector<std::string> args() const;
  /// Sets what the flags name (a --peer list replaces the configured peers), then
  /// validate(config, "command line").
  void apply(TransportConfig& config) const;
  /// Defaults, then the file (config_file or HDRIVE_TRANSPORT_CONFIG), the environment, the flags.
  [[nodiscard]] TransportConfig resolve() const;
};

/// Registers the transport flags on `parser` (a section of its --help, generated from the key
/// table), collecting them into `flags`; with `config_file_flag` also --transport-config FILE.
void add_transport_flags(cli::ArgParser& parser, TransportFlags& flags, bool config_file_flag = false);

/// Checks ranges and characters; throws ConfigError naming `source`.
void validate(const TransportConfig& config, const std::string& source);

}  // namespace hdrive::transport
