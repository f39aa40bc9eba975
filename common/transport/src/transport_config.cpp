// Transport configuration: YAML section, environment and flags (see transport_config.h).

#include "hdrive/transport/transport_config.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace hdrive::transport {

ConfigError::ConfigError(std::string source, std::string key, const std::string& problem)
    : std::runtime_error(source + ": " + key + ": " + problem), source_(std::move(source)), key_(std::move(key)) {}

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

std::string at_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

// Typed reads of YAML scalars with errors naming source and key.
template <class V>
V read_as(const YAML::Node& n, const std::string& source, const std::string& key, const char* expected) {
  if (!n.IsScalar()) throw ConfigError(source, key, std::string("expected ") + expected + ", got " + scalar_text(n) + at_line(n));
  try {
    return n.as<V>();
  } catch (const YAML::Exception&) {
    throw ConfigError(source, key, std::string("expected ") + expected + ", got " + scalar_text(n) + at_line(n));
  }
}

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

void check_keys(const YAML::Node& map, const std::set<std::string>& known, const std::string& source,
                const std::string& prefix) {
  for (const auto& kv : map) {
    // A list or map as a key would escape as YAML::BadConversion, without the source's name.
    if (!kv.first.IsScalar()) throw ConfigError(source, prefix + "?", "a key is not a name (a list or map)" + at_line(kv.first));
    const std::string k = kv.first.as<std::string>();
    if (known.count(k) == 0) {
      std::string list;
      for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
      throw ConfigError(source, prefix + k, "unknown key" + at_line(kv.first) + "; known keys: " + list);
    }
  }
}

void parse_qos(const YAML::Node& q, const std::string& source, QosSettings& s) {
  const std::string p = "transport.qos.";
  if (!q.IsMap()) throw ConfigError(source, "transport.qos", "expected a map, got " + scalar_text(q) + at_line(q));
  check_keys(q, {"fast_path_depth", "telemetry_depth", "supervision_deadline", "supervision_lease", "command_max_blocking"},
             source, p);
  if (q["fast_path_depth"]) s.fast_path_depth = read_as<std::int32_t>(q["fast_path_depth"], source, p + "fast_path_depth", "an integer");
  if (q["telemetry_depth"]) s.telemetry_depth = read_as<std::int32_t>(q["telemetry_depth"], source, p + "telemetry_depth", "an integer");
  if (q["supervision_deadline"]) s.supervision_deadline = read_as<double>(q["supervision_deadline"], source, p + "supervision_deadline", "seconds");
  if (q["supervision_lease"]) s.supervision_lease = read_as<double>(q["supervision_lease"], source, p + "supervision_lease", "seconds");
  if (q["command_max_blocking"]) s.command_max_blocking = read_as<double>(q["command_max_blocking"], source, p + "command_max_blocking", "seconds");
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

void parse_security(const YAML::Node& n, const std::string& source, SecurityConfig& s) {
  if (!n.IsMap()) throw ConfigError(source, "transport.security", "expected a map {dir: DIR, identity: NAME}, got " + scalar_text(n) + at_line(n));
  check_keys(n, {"dir", "identity"}, source, "transport.security.");
  if (!n["dir"]) throw ConfigError(source, "transport.security.dir", "missing: the folder `hdrive security init` wrote" + at_line(n));
  s.dir = beside_file(source, read_as<std::string>(n["dir"], source, "transport.security.dir", "a path"));
  if (n["identity"]) s.identity = read_as<std::string>(n["identity"], source, "transport.security.identity", "a name");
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
  if (!t.IsMap()) throw ConfigError(source, "transport", "expected a map, got " + scalar_text(t) + at_line(t));
  check_keys(t, {"domain", "partition", "interface", "multicast", "peers", "shm", "shm_log_level", "roudi", "qos", "dds",
                  "discovery_server", "security"}, source,
             "transport.");
  if (t["domain"]) c.domain = parse_domain_text(read_as<std::string>(t["domain"], source, "transport.domain", "a domain id"), source, "transport.domain");
  if (t["partition"]) c.partition = read_as<std::string>(t["partition"], source, "transport.partition", "a string");
  if (t["interface"]) c.network_interface = read_as<std::string>(t["interface"], source, "transport.interface", "a string");
  if (t["multicast"]) c.multicast = read_as<bool>(t["multicast"], source, "transport.multicast", "true|false");
  if (t["shm"]) c.shm = parse_shm(read_as<std::string>(t["shm"], source, "transport.shm", "on|off|auto"), source, "transport.shm");
  if (t["dds"]) c.vendor = parse_vendor(read_as<std::string>(t["dds"], source, "transport.dds", "cyclonedds|fastdds|memory"), source, "transport.dds");
  if (t["discovery_server"]) c.discovery_server = read_as<std::string>(t["discovery_server"], source, "transport.discovery_server", "ADDR:PORT");
  if (t["shm_log_level"]) c.shm_log_level = read_as<std::string>(t["shm_log_level"], source, "transport.shm_log_level", "a string");
  if (const YAML::Node peers = t["peers"]) {
    if (!peers.IsSequence()) throw ConfigError(source, "transport.peers", "expected a list of addresses, got " + scalar_text(peers) + at_line(peers));
    c.peers.clear();
    for (const auto& p : peers) c.peers.push_back(read_as<std::string>(p, source, "transport.peers", "an address"));
  }
  if (const YAML::Node r = t["roudi"]) {
    if (!r.IsMap()) throw ConfigError(source, "transport.roudi", "expected a map, got " + scalar_text(r) + at_line(r));
    check_keys(r, {"socket", "config"}, source, "transport.roudi.");
    if (r["socket"]) c.roudi_socket = read_as<std::string>(r["socket"], source, "transport.roudi.socket", "a path");
    if (r["config"]) c.roudi_config = read_as<std::string>(r["config"], source, "transport.roudi.config", "a path");
  }
  if (t["qos"]) parse_qos(t["qos"], source, c.qos);
  if (t["security"]) parse_security(t["security"], source, c.security);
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
