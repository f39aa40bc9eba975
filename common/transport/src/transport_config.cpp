// Transport configuration: YAML section, environment and flags (see transport_config.h).

#include "hdrive/transport/transport_config.h"

#include <yaml-cpp/yaml.h>

#include "hdrive/cli/arg_parser.h"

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

namespace {

// The settings a flag and an environment variable can give: one row each, read by
// apply_transport_environment, add_transport_flags (whose --help text is the key's meaning from
// kTransportKeys) and TransportFlags::apply.
struct Setting {
  const char* flag;     // without "--"
  const char* key;      // in kTransportKeys
  const char* env;      // HDRIVE_*
  const char* metavar;
  const char* note;     // appended to the key's meaning in --help
  // Sets the value; `source` and `name` (the flag or variable) for errors. --peer appends.
  void (*set)(TransportConfig&, const std::string& text, const std::string& source, const std::string& name);
};

constexpr Setting kSettings[] = {
    {"domain", "domain", "HDRIVE_DOMAIN", "N", "",
     [](TransportConfig& c, const std::string& v, const std::string& s, const std::string& n) { c.domain = parse_domain_text(v, s, n); }},
    {"partition", "partition", "HDRIVE_PARTITION", "P", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.partition = v; }},
    {"interface", "interface", "HDRIVE_INTERFACE", "IF", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.network_interface = v; }},
    {"peer", "peers", "HDRIVE_PEERS", "ADDR", "repeatable, replaces the configured list; HDRIVE_PEERS is a comma list",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) {
       for (auto& p : split_commas(v)) c.peers.push_back(std::move(p));
     }},
    {"multicast", "multicast", "HDRIVE_MULTICAST", "on|off", "",
     [](TransportConfig& c, const std::string& v, const std::string& s, const std::string& n) { c.multicast = parse_on_off(v, s, n); }},
    {"shm", "shm", "HDRIVE_SHM", "on|off|auto", "",
     [](TransportConfig& c, const std::string& v, const std::string& s, const std::string& n) { c.shm = parse_shm(v, s, n); }},
    {"roudi-socket", "roudi.socket", "HDRIVE_ROUDI_SOCKET", "PATH", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.roudi_socket = v; }},
    {"dds", "dds", "HDRIVE_DDS", "cyclonedds|fastdds|memory", "",
     [](TransportConfig& c, const std::string& v, const std::string& s, const std::string& n) { c.vendor = parse_vendor(v, s, n); }},
    {"discovery-server", "discovery_server", "HDRIVE_DISCOVERY_SERVER", "ADDR:PORT", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.discovery_server = v; }},
    {"security-dir", "security.dir", "HDRIVE_SECURITY_DIR", "DIR", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.security.dir = v; }},
    {"identity", "security.identity", "HDRIVE_SECURITY_IDENTITY", "NAME", "",
     [](TransportConfig& c, const std::string& v, const std::string&, const std::string&) { c.security.identity = v; }},
};

const Setting* setting_of_flag(std::string_view flag) {
  for (const auto& s : kSettings) {
    if (flag.size() > 2 && flag.substr(2) == s.flag) return &s;
  }
  return nullptr;
}

std::string flag_help(const Setting& s) {
  std::string help;
  for (const auto& k : kTransportKeys) {
    if (k.name != s.key) continue;
    help = k.meaning;
    if (!k.bounds.empty() && k.bounds != s.metavar) help += std::string("; ") + std::string(k.bounds);
  }
  if (*s.note != '\0') help += std::string("; ") + s.note;
  return help + " (transport." + s.key + ", " + s.env + ")";
}

}  // namespace

void apply_transport_environment(TransportConfig& c) {
  for (const auto& s : kSettings) {
    const char* v = std::getenv(s.env);
    if (v == nullptr) continue;
    if (std::string_view(s.key) == "peers") c.peers.clear();  // the variable's list replaces the file's
    s.set(c, v, "environment", s.env);
  }
  validate(c, "environment");
}

bool TransportFlags::has(std::string_view flag) const noexcept {
  for (const auto& [f, v] : given) {
    if (f == flag) return true;
  }
  return false;
}

std::vector<std::string> TransportFlags::args() const {
  std::vector<std::string> out;
  for (const auto& [f, v] : given) {
    out.push_back(f);
    out.push_back(v);
  }
  return out;
}

void TransportFlags::apply(TransportConfig& c) const {
  bool peers_cleared = false;
  for (const auto& [f, v] : given) {
    const Setting* s = setting_of_flag(f);
    if (s == nullptr) continue;  // only add_transport_flags fills `given`
    if (std::string_view(s->key) == "peers" && !peers_cleared) {
      c.peers.clear();  // flags replace the configured list
      peers_cleared = true;
    }
    s->set(c, v, "command line", f);
  }
  validate(c, "command line");
}

TransportConfig TransportFlags::resolve() const {
  std::string file = config_file;
  if (const char* v = std::getenv("HDRIVE_TRANSPORT_CONFIG"); file.empty() && v != nullptr) file = v;
  TransportConfig c = file.empty() ? TransportConfig{} : load_transport_config(file);
  apply_transport_environment(c);
  apply(c);
  return c;
}

void add_transport_flags(cli::ArgParser& p, TransportFlags& flags, bool config_file_flag) {
  p.section("transport options (over the file's transport section and the HDRIVE_* variables; docs/transport.md)");
  if (config_file_flag) {
    p.option("transport-config", &flags.config_file, "FILE",
             "a file whose transport: section gives the settings the flags and variables do not (HDRIVE_TRANSPORT_CONFIG)");
  }
  for (const auto& s : kSettings) {
    const std::string flag = std::string("--") + s.flag;
    p.custom(s.flag, s.metavar, flag_help(s), [&flags, &s, flag](const std::string& v) {
      // Each value alone must make a valid configuration; what several settings must agree on
      // (security and shm, ...) is checked by apply(), after the file and the environment.
      try {
        TransportConfig scratch;
        s.set(scratch, v, "command line", flag);
        validate(scratch, "command line");
      } catch (const ConfigError& e) {
        return e.problem();
      }
      flags.given.emplace_back(flag, v);
      return std::string();
    });
  }
  p.section("");
}

}  // namespace hdrive::transport
