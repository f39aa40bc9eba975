// Transport configuration: YAML section, environment and flags (see transport_config.h).

#include "hdrive/transport/transport_config.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace hdrive::transport {

std::string_view shm_mode_name(ShmMode m) noexcept {
  switch (m) {
    case ShmMode::off: return "off";
    case ShmMode::on: return "on";
    case ShmMode::automatic: return "auto";
  }
  return "?";
}

std::string_view vendor_name(Vendor v) noexcept {
  switch (v) {
    case Vendor::cyclonedds: return "cyclonedds";
    case Vendor::fastdds: return "fastdds";
    case Vendor::memory: return "memory";
  }
  return "?";
}

namespace {

constexpr std::uint32_t kMaxDomain = 232;  // highest id whose RTPS ports fit in 16 bits

using config::Type;
// The `transport:` keys. Bounds are validate()'s (it checks files, environment and flags alike);
// defaults are TransportConfig's (tests/transport checks that each one reads back as the default).
constexpr config::Key kTransportKeys[] = {
    {"domain", Type::integer, "", "0..232 (0..230 with security)", "0", "DDS domain id (UDP port block 7400 + 250 d)", false, "a domain id"},
    {"partition", Type::text, "", "no <>&\"'", "\"\"", "DDS partition of every reader and writer; \"\" = the default partition", false, "a string"},
    {"interface", Type::text, "", "no <>&\"'", "\"\"", "network interface name (lo, eth0) or address; \"\" = the vendor's choice", false, "a string"},
    {"multicast", Type::boolean, "", "", "true", "SPDP and data multicast; false: unicast discovery through peers", false, "true|false"},
    {"peers", Type::texts, "", "no <>&\"'", "[]", "unicast discovery peers (host names or addresses); with peers, participant indices are automatic", false, "a list of addresses"},
    {"shm", Type::choice, "", "on|off|auto", "auto", "iceoryx shared memory: on (RouDi required), off, auto (when RouDi runs)", false, "on|off|auto"},
    {"shm_log_level", Type::choice, "", "off|fatal|error|warn|info|debug|verbose", "warn", "iceoryx log level inside Cyclone DDS", false, "a string"},
    {"roudi.socket", Type::path, "", "non-empty", "/tmp/roudi", "RouDi's unix socket (iceoryx 2.0)"},
    {"roudi.config", Type::path, "", "", "deploy/roudi.toml", "named in the \"start RouDi\" message only"},
    {"dds", Type::choice, "", "cyclonedds|fastdds|memory", "cyclonedds", "the DDS vendor (memory: in-process, unit tests only)", false, "cyclonedds|fastdds|memory"},
    {"discovery_server", Type::text, "", "ADDR:PORT", "\"\"", "Fast DDS only: the Discovery Server this participant is a client of; \"\" = none", false, "ADDR:PORT"},
    {"security", Type::map, "", "", "", "DDS Security (docs/security.md); absent = off", false, "a map {dir: DIR, identity: NAME}"},
    {"security.dir", Type::path, "", "no <>&\"'", "", "the folder `hdrive security init` wrote (relative: to this file's folder when it exists there)", true},
    {"security.identity", Type::text, "", "letters, digits, _ and -", "\"\"", "subfolder of dir; services default to their own name, tools name theirs", false, "a name"},
    {"qos.fast_path_depth", Type::integer, "samples", "1..1024 (<= 256 with shared memory)", "8", "history depth of the fast_path profile"},
    {"qos.telemetry_depth", Type::integer, "samples", "1..1024 (<= 256 with shared memory)", "8", "history depth of the telemetry profile"},
    {"qos.supervision_deadline", Type::number, "s", "(0, 3600)", "0.5", "deadline of the supervision profile", false, "seconds"},
    {"qos.supervision_lease", Type::number, "s", "(0, 3600)", "1.0", "liveliness lease of the supervision profile", false, "seconds"},
    {"qos.command_max_blocking", Type::number, "s", "[0, 60)", "0.1", "reliable max blocking of the command profile", false, "seconds"},
};

std::uint32_t parse_domain_text(const std::string& text, const std::string& source, const std::string& key) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-' || v > kMaxDomain)
    throw ConfigError(source, key, "expected a domain id 0.." + std::to_string(kMaxDomain) + ", got '" + text + "'");
  return static_cast<std::uint32_t>(v);
}

bool parse_on_off(const std::string& text, const std::string& source, const std::string& key) {
  if (text == "on" || text == "true") return true;
  if (text == "off" || text == "false") return false;
  throw ConfigError(source, key, "expected on|off, got '" + text + "'");
}

ShmMode parse_shm(const std::string& text, const std::string& source, const std::string& key) {
  if (text == "on" || text == "true") return ShmMode::on;
  if (text == "off" || text == "false") return ShmMode::off;
  if (text == "auto") return ShmMode::automatic;
  throw ConfigError(source, key, "expected on|off|auto, got '" + text + "'");
}

Vendor parse_vendor(const std::string& text, const std::string& source, const std::string& key) {
  if (text == "cyclonedds" || text == "cyclone") return Vendor::cyclonedds;
  if (text == "fastdds" || text == "fastrtps") return Vendor::fastdds;
  if (text == "memory") return Vendor::memory;
  throw ConfigError(source, key, "expected cyclonedds|fastdds|memory, got '" + text + "'");
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

bool safe_xml_text(const std::string& s) {
  return s.find_first_of("<>&\"'") == std::string::npos;
}

// A relative security.dir is relative to the file's folder when it exists there, else to the
// current folder (as the deployment file's other paths).
std::string beside_file(const std::string& file, const std::string& p) {
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  const auto beside = std::filesystem::path(file).parent_path() / p;
  return std::filesystem::exists(beside) ? beside.string() : p;
}

void validate_security(const TransportConfig& c, const std::string& source) {
  const SecurityConfig& s = c.security;
  for (const char ch : s.identity) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      throw ConfigError(source, "transport.security.identity", "expected a name of letters, digits, '_' and '-', got '" + s.identity + "'");
  }
  if (!s.enabled()) return;
  if (!safe_xml_text(s.dir)) throw ConfigError(source, "transport.security.dir", "must not contain <>&\"'");
  if (c.domain > kMaxSecureDomain)
    throw ConfigError(source, "transport.domain", "must be 0.." + std::to_string(kMaxSecureDomain) +
                                                      " with transport.security (the DDS Security documents cover 0.." +
                                                      std::to_string(kMaxSecureDomain) + ")");
  if (c.vendor == Vendor::memory)
    throw ConfigError(source, "transport.security", "is set but dds is memory (no middleware, nothing to secure); use cyclonedds or fastdds");
  // Raw iceoryx (the local fast path) and the vendors' own shared memory carry no DDS Security:
  // a secured participant runs UDP only, so `shm: on` contradicts it.
  if (c.shm == ShmMode::on)
    throw ConfigError(source, "transport.shm", "is on but transport.security is set: shared memory (the raw iceoryx fast path) "
                                               "bypasses DDS Security; use shm: auto or off (a secured participant uses UDP only)");
  if (s.single_vendor && *s.single_vendor != c.vendor)
    throw ConfigError(source, "transport.dds",
                      std::string(vendor_name(c.vendor)) + " in a secured deployment of " + std::string(vendor_name(*s.single_vendor)) +
                          ": " + std::string(kSecurityVendorReason));
}

}  // namespace

config::Table transport_keys() noexcept { return kTransportKeys; }

void validate(const TransportConfig& c, const std::string& source) {
  if (c.domain > kMaxDomain) throw ConfigError(source, "transport.domain", "must be 0.." + std::to_string(kMaxDomain));
  const QosSettings& q = c.qos;
  // Volatile keep-last topics go over SHM at any depth (the 16-sample limit is for
  // transient-local history); deep reader histories let a descheduled logger catch up.
  if (q.fast_path_depth < 1 || q.fast_path_depth > 1024)
    throw ConfigError(source, "transport.qos.fast_path_depth", "must be 1..1024");
  // Over SHM each sample in a reader's history holds an iceoryx chunk; iceoryx lets a
  // subscriber hold at most 256 at once (TOO_MANY_CHUNKS_HELD_IN_PARALLEL beyond).
  if (c.shm != ShmMode::off && c.vendor != Vendor::memory && (q.fast_path_depth > 256 || q.telemetry_depth > 256))
    throw ConfigError(source, "transport.qos.fast_path_depth",
                      "must be <= 256 with shared memory (iceoryx holds a chunk per history sample); use shm: off for deeper histories");
  if (q.telemetry_depth < 1 || q.telemetry_depth > 1024)
    throw ConfigError(source, "transport.qos.telemetry_depth", "must be 1..1024");
  if (!(q.supervision_deadline > 0.0 && q.supervision_deadline < 3600.0))
    throw ConfigError(source, "transport.qos.supervision_deadline", "must be in (0, 3600) s");
  if (!(q.supervision_lease > 0.0 && q.supervision_lease < 3600.0))
    throw ConfigError(source, "transport.qos.supervision_lease", "must be in (0, 3600) s");
  if (!(q.command_max_blocking >= 0.0 && q.command_max_blocking < 60.0))
    throw ConfigError(source, "transport.qos.command_max_blocking", "must be in [0, 60) s");
  if (!safe_xml_text(c.partition)) throw ConfigError(source, "transport.partition", "must not contain <>&\"'");
  if (!safe_xml_text(c.network_interface)) throw ConfigError(source, "transport.interface", "must not contain <>&\"'");
  for (const auto& p : c.peers)
    if (p.empty() || !safe_xml_text(p)) throw ConfigError(source, "transport.peers", "bad peer '" + p + "'");
  if (c.shm_log_level != "off" && c.shm_log_level != "fatal" && c.shm_log_level != "error" && c.shm_log_level != "warn" &&
      c.shm_log_level != "info" && c.shm_log_level != "debug" && c.shm_log_level != "verbose")
    throw ConfigError(source, "transport.shm_log_level", "expected off|fatal|error|warn|info|debug|verbose, got '" + c.shm_log_level + "'");
  if (c.roudi_socket.empty()) throw ConfigError(source, "transport.roudi.socket", "must not be empty");
  if (!c.discovery_server.empty()) {
    const std::size_t colon = c.discovery_server.rfind(':');
    const std::string port = colon == std::string::npos ? "" : c.discovery_server.substr(colon + 1);
    char* end = nullptr;
    const unsigned long v = port.empty() ? 0 : std::strtoul(port.c_str(), &end, 10);
    if (colon == 0 || port.empty() || *end != '\0' || v == 0 || v > 65535)
      throw ConfigError(source, "transport.discovery_server", "expected ADDR:PORT (e.g. 127.0.0.1:11811), got '" + c.discovery_server + "'");
  }
  validate_security(c, source);
}

TransportConfig parse_transport_section(const YAML::Node& t, const std::string& source, TransportConfig c) {
  const config::Reader r(t, transport_keys(), source, "transport");
  if (const auto v = r.scalar("domain")) c.domain = parse_domain_text(*v, source, "transport.domain");
  (void)r.read("partition", c.partition);
  (void)r.read("interface", c.network_interface);
  (void)r.read("multicast", c.multicast);
  if (const auto v = r.scalar("shm")) c.shm = parse_shm(*v, source, "transport.shm");
  if (const auto v = r.scalar("dds")) c.vendor = parse_vendor(*v, source, "transport.dds");
  (void)r.read("discovery_server", c.discovery_server);
  (void)r.read("shm_log_level", c.shm_log_level);
  if (auto peers = r.texts("peers")) c.peers = std::move(*peers);
  (void)r.read("roudi.socket", c.roudi_socket);
  (void)r.read("roudi.config", c.roudi_config);
  (void)r.read("qos.fast_path_depth", c.qos.fast_path_depth);
  (void)r.read("qos.telemetry_depth", c.qos.telemetry_depth);
  (void)r.read("qos.supervision_deadline", c.qos.supervision_deadline);
  (void)r.read("qos.supervision_lease", c.qos.supervision_lease);
  (void)r.read("qos.command_max_blocking", c.qos.command_max_blocking);
  if (r.has("security")) {
    if (!r.has("security.dir")) r.fail("security.dir", "missing: the folder `hdrive security init` wrote");
    std::string dir;
    (void)r.read("security.dir", dir);
    c.security.dir = beside_file(source, dir);
    (void)r.read("security.identity", c.security.identity);
  }
  validate(c, source);
  return c;
}

TransportConfig load_transport_config(const std::string& path) {
  // yaml-cpp leaks its buffer when reading a directory fails (found by tests/fuzz).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, "(file)", "is a directory, not a file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, "(file)", "cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "(file)", std::string("not valid YAML: ") + e.what());
  } catch (const std::ios_base::failure&) {
    // libstdc++ opens a directory, then throws this on the first read.
    throw ConfigError(path, "(file)", "cannot read file (a directory?)");
  }
  if (!root.IsMap() || !root["transport"]) throw ConfigError(path, "transport", "missing section 'transport:'");
  return parse_transport_section(root["transport"], path, TransportConfig{});
}

void apply_transport_environment(TransportConfig& c) {
  auto env = [](const char* name) -> const char* { return std::getenv(name); };
  if (const char* v = env("HDRIVE_DOMAIN")) c.domain = parse_domain_text(v, "environment", "HDRIVE_DOMAIN");
  if (const char* v = env("HDRIVE_PARTITION")) c.partition = v;
  if (const char* v = env("HDRIVE_INTERFACE")) c.network_interface = v;
  if (const char* v = env("HDRIVE_PEERS")) c.peers = split_commas(v);
  if (const char* v = env("HDRIVE_MULTICAST")) c.multicast = parse_on_off(v, "environment", "HDRIVE_MULTICAST");
  if (const char* v = env("HDRIVE_SHM")) c.shm = parse_shm(v, "environment", "HDRIVE_SHM");
  if (const char* v = env("HDRIVE_ROUDI_SOCKET")) c.roudi_socket = v;
  if (const char* v = env("HDRIVE_DDS")) c.vendor = parse_vendor(v, "environment", "HDRIVE_DDS");
  if (const char* v = env("HDRIVE_DISCOVERY_SERVER")) c.discovery_server = v;
  if (const char* v = env("HDRIVE_SECURITY_DIR")) c.security.dir = v;
  if (const char* v = env("HDRIVE_SECURITY_IDENTITY")) c.security.identity = v;
  validate(c, "environment");
}

std::vector<std::string> apply_transport_flags(TransportConfig& c, const std::vector<std::string>& args) {
  std::vector<std::string> rest;
  bool peers_from_flags = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw ConfigError("command line", a, "needs a value");
      return args[++i];
    };
    if (a == "--domain") c.domain = parse_domain_text(value(), "command line", a);
    else if (a == "--partition") c.partition = value();
    else if (a == "--interface") c.network_interface = value();
    else if (a == "--multicast") c.multicast = parse_on_off(value(), "command line", a);
    else if (a == "--shm") c.shm = parse_shm(value(), "command line", a);
    else if (a == "--roudi-socket") c.roudi_socket = value();
    else if (a == "--dds") c.vendor = parse_vendor(value(), "command line", a);
    else if (a == "--discovery-server") c.discovery_server = value();
    else if (a == "--security-dir") c.security.dir = value();
    else if (a == "--identity") c.security.identity = value();
    else if (a == "--peer") {
      if (!peers_from_flags) c.peers.clear();  // flags replace the configured list
      peers_from_flags = true;
      c.peers.push_back(value());
    } else rest.push_back(a);
  }
  validate(c, "command line");
  return rest;
}

TransportConfig transport_config_from_args(int argc, const char* const* argv, std::vector<std::string>* rest) {
  std::vector<std::string> args;
  std::string file;
  if (const char* v = std::getenv("HDRIVE_TRANSPORT_CONFIG")) file = v;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--transport-config") {
      if (i + 1 >= argc) throw ConfigError("command line", a, "needs a file name");
      file = argv[++i];
    } else {
      args.push_back(a);
    }
  }
  TransportConfig c = file.empty() ? TransportConfig{} : load_transport_config(file);
  apply_transport_environment(c);
  std::vector<std::string> remaining = apply_transport_flags(c, args);
  if (rest != nullptr) *rest = std::move(remaining);
  return c;
}

}  // namespace hdrive::transport
