#include "hdrive/service/deployment.h"

#include <arpa/inet.h>

#include <cctype>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hdrive/params/plant_params.h"
#include "hdrive/service/config_section.h"
#include "hdrive/tuning/params.h"

namespace hdrive::service {
namespace {

/// The declaration of a live parameter (its bounds and default bound the configured value too).
const tuning::ParamDecl& declared(const tuning::ServiceTable& table, std::string_view name) {
  return table.params[*table.find(name)];
}

runtime::RealtimeConfig parse_realtime(ConfigSection s) {
  runtime::RealtimeConfig rt;
  const std::string policy = s.choice("policy", "other", {"other", "fifo", "rr"});
  rt.policy = runtime::parse_policy(policy);
  rt.priority = s.integer("priority", rt.policy == runtime::SchedPolicy::other ? 0 : 80, 0, 99);
  rt.cpus = s.integers("cpus");
  rt.lockstep_cpus = s.integers("lockstep_cpus");
  rt.lock_memory = s.boolean("lock_memory", false);
  s.finish();
  try {
    runtime::validate(rt);
  } catch (const std::invalid_argument& e) {
    s.fail("", e.what());
  }
  return rt;
}

/// Relative paths in the file are relative to the file's folder, then to the current folder.
std::string resolve(const std::string& file, const std::string& p) {
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  const auto beside = std::filesystem::path(file).parent_path() / p;
  std::error_code ec;  // e.g. a name too long: not beside the file, then
  return std::filesystem::exists(beside, ec) ? beside.string() : p;
}

bool lists_in(const std::vector<std::string>& names, const std::string& name) {
  for (const auto& n : names) {
    if (n == name) return true;
  }
  return false;
}

bool is_plant_source(const std::string& name) { return name == "sim" || name == "bridge"; }

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<HostSettings> parse_hosts(ConfigSection hosts) {
  std::vector<HostSettings> out;
  for (const auto& name : hosts.keys()) {
    ConfigSection h = hosts.section(name);
    HostSettings host;
    host.name = name;
    host.address = h.text("address", "");
    host.network_interface = h.text("interface", "");
    if (h.has("shm")) {
      const std::string shm = h.choice("shm", "auto", {"on", "off", "auto"});
      host.shm = shm == "on" ? transport::ShmMode::on : shm == "off" ? transport::ShmMode::off : transport::ShmMode::automatic;
    }
    const std::string roudi = h.choice("roudi", "launch", {"launch", "system", "none"});
    host.roudi = roudi == "system" ? RoudiProvider::system : roudi == "none" ? RoudiProvider::none : RoudiProvider::launch;
    if (host.roudi == RoudiProvider::none && host.shm == transport::ShmMode::on) {
      h.fail("shm", "is on but roudi is none: shared memory needs a RouDi on this host (roudi: launch or system)");
    }
    h.finish();
    out.push_back(std::move(host));
  }
  if (out.empty()) hosts.fail("", "lists no host (leave hosts: out to run everything on one machine)");
  return out;
}

/// services.dashboard: the subcommand's options (hdrive dashboard --help), its defaults and its
/// refusal of an address off loopback without a token. A token_file is read here, so a missing
/// or empty one stops hdrive launch before anything starts.
DashboardSettings parse_dashboard(ConfigSection& s, const std::string& file) {
  DashboardSettings ds;
  ds.bind = s.text("bind", ds.bind);
  if (ds.bind.empty()) s.fail("bind", "is empty: an address to listen on (default 127.0.0.1)");
  ds.port = s.integer("port", ds.port, 0, 65535);
  ds.token = s.text("token", "");
  if (const std::string tf = resolve(file, s.text("token_file", "")); !tf.empty()) {
    if (!ds.token.empty()) s.fail("token_file", "and token are both set: give one");
    std::ifstream in(tf);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) s.fail("token_file", "cannot read '" + tf + "'");
    ds.token = text.str();
    while (!ds.token.empty() && std::isspace(static_cast<unsigned char>(ds.token.back()))) ds.token.pop_back();
    if (ds.token.empty()) s.fail("token_file", "'" + tf + "' is empty");
  }
  ds.read_only = s.boolean("read_only", ds.read_only);
  ds.client_queue = s.integer("client_queue", ds.client_queue, 4, 100000);
  ds.client_sndbuf = s.integer("client_sndbuf", ds.client_sndbuf, 0, 64 << 20);
  ds.history = s.number("history", ds.history, 0.0, 600.0);
  ds.ack_timeout = s.number("ack_timeout", ds.ack_timeout, 0.1, 600.0);
  ds.web = resolve(file, s.text("web", ""));
  if (!is_loopback_address(ds.bind) && ds.token.empty()) {
    s.fail("bind", ds.bind + " is reachable from other hosts: set services.dashboard.token or token_file "
                   "(hdrive dashboard refuses it as it refuses --bind without --token)");
  }
  return ds;
}

/// Placement rules; `services` is the services: section (for error locations).
void check_placement(const DeploymentConfig& d, ConfigSection& services) {
  if (d.hosts.empty()) return;
  for (const auto& h : d.hosts) {
    if (h.roudi == RoudiProvider::none && !h.shm && d.transport.shm == transport::ShmMode::on) {
      throw ConfigError(d.path + ": hosts." + h.name + ".roudi: none, but transport.shm is on: a host without RouDi "
                        "cannot use shared memory (set hosts." + h.name + ".shm: off, or roudi: launch|system)");
    }
  }
  std::vector<std::string> sources;
  for (const auto& name : d.services) {
    if (is_plant_source(name)) sources.push_back(name);
  }
  if (sources.size() == 2 && d.settings.at("sim").host != d.settings.at("bridge").host) {
    services.fail("bridge.host", "sim and bridge are both plant sources: both may be listed (select-plant swaps them) "
                                 "only on the same host, so the servo's fast path stays local; sim is on '" +
                                     d.settings.at("sim").host + "', bridge on '" + d.settings.at("bridge").host + "'");
  }
  if (lists_in(d.services, "servo") && !sources.empty() && !d.fast_path_network) {
    const std::string& servo_host = d.settings.at("servo").host;
    const std::string& source_host = d.settings.at(sources.front()).host;
    if (servo_host != source_host) {
      services.fail("servo.host", "'" + servo_host + "' is away from the plant source " + sources.front() + " on '" +
                                      source_host + "': the fast path (measured_state, current_command) would leave "
                                      "shared memory; place them together or set graph.fast_path: network");
    }
  }
}

/// DDS Security does not interoperate between the vendors: a secured deployment names one, which
/// every participant started from it must use (SecurityConfig::single_vendor, checked by validate()).
void check_secured_vendor(DeploymentConfig& d) {
  if (!d.transport.security.enabled()) return;
  std::string cyclone, fast;
  for (const auto& name : d.services) {
    const auto& v = d.settings.at(name).vendor;
    std::string& list = v.value_or(d.transport.vendor) == transport::Vendor::fastdds ? fast : cyclone;
    list += (list.empty() ? "" : ", ") + name;
  }
  if (!cyclone.empty() && !fast.empty()) {
    throw ConfigError(d.path + ": transport.security: mixed vendors (cyclonedds: " + cyclone + "; fastdds: " + fast + "): " +
                      std::string(transport::kSecurityVendorReason));
  }
  d.transport.security.single_vendor = fast.empty() ? transport::Vendor::cyclonedds : transport::Vendor::fastdds;
}

}  // namespace

const HostSettings* find_host(const DeploymentConfig& d, const std::string& name) {
  for (const auto& h : d.hosts) {
    if (h.name == name) return &h;
  }
  return nullptr;
}

std::vector<std::string> services_on(const DeploymentConfig& d, const std::string& host) {
  if (host.empty()) return d.services;
  if (find_host(d, host) == nullptr) {
    std::vector<std::string> names;
    for (const auto& h : d.hosts) names.push_back(h.name);
    throw ConfigError(d.path + ": hosts: no host '" + host + "'" +
                                           (names.empty() ? " (the file has no hosts: section)" : " (hosts: " + joined(names) + ")"));
  }
  std::vector<std::string> out;
  for (const auto& name : d.services) {
    if (d.settings.at(name).host == host) out.push_back(name);
  }
  return out;
}

transport::ShmMode shm_on_host(const DeploymentConfig& d, const std::string& host) {
  const HostSettings* h = find_host(d, host);
  if (h == nullptr) return d.transport.shm;
  if (h->roudi == RoudiProvider::none) return transport::ShmMode::off;
  return h->shm.value_or(d.transport.shm);
}

transport::TransportConfig transport_for(const DeploymentConfig& d, const std::string& service) {
  transport::TransportConfig t = d.transport;
  const auto s = d.settings.find(service);
  if (s == d.settings.end()) return t;
  if (s->second.vendor) t.vendor = *s->second.vendor;
  if (t.security.enabled() && t.security.identity.empty()) {
    // The dashboard sends operator commands and parameter sets as hdrive cmd does: an operator's
    // authority (docs/security.md), a viewer's when it may not.
    t.security.identity = !is_tool_service(service) ? service : d.dashboard.read_only ? "viewer" : "operator";
  }
  if (is_tool_service(service)) t.shm = transport::ShmMode::off;
  if (const HostSettings* h = find_host(d, s->second.host)) {
    if (!h->network_interface.empty()) t.network_interface = h->network_interface;
    if (!is_tool_service(service)) t.shm = shm_on_host(d, h->name);
  }
  // A Discovery Server client learns its peers from the server: no host-address peer list then.
  if (!t.multicast && t.peers.empty() && t.discovery_server.empty()) {
    for (const auto& h : d.hosts) {
      if (!h.address.empty()) t.peers.push_back(h.address);
    }
  }
  return t;
}

const std::vector<std::string>& known_services() {
  static const std::vector<std::string> names{"sim", "servo", "supervisor", "logger", "bridge", "telemetry"};
  return names;
}

const std::vector<std::string>& tool_services() {
  static const std::vector<std::string> names{"dashboard"};
  return names;
}

bool is_tool_service(const std::string& name) { return lists_in(tool_services(), name); }

bool is_loopback_address(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, address.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

const char* timing_name(Timing t) { return t == Timing::lockstep ? "lockstep" : "realtime"; }

DeploymentConfig load_deployment(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  DeploymentConfig d;
  d.path = path;
  ConfigSection top(root, path, "");
  if (top.has("transport")) {
    (void)top.section("transport");
    d.transport = transport::parse_transport_section(root["transport"], path);
  }
  nodes::SimulationConfig& c = d.simulation;

  ConfigSection graph = top.section("graph");
  c.rate = graph.number("rate", 2000.0, 1.0, 10000.0);
  d.timing = graph.choice("timing", "realtime", {"realtime", "lockstep"}) == "lockstep" ? Timing::lockstep
                                                                                        : Timing::realtime;
  c.experiment = graph.choice("experiment", "periodic", {"periodic", "constant", "stabilise", "stabilise-mirrored"});
  c.duration = graph.number("duration", 0.0, 0.0, 86400.0);
  d.lockstep_timeout = graph.number("lockstep_timeout", 2.0, 0.01, 60.0);
  d.fast_path_network = graph.choice("fast_path", "host", {"host", "network"}) == "network";
  // Scheduled parameter changes, "K:SERVICE.NAME=VALUE" as `hdrive simulate --set-at` takes them.
  for (const std::string& text : graph.texts("set_at")) {
    try {
      c.schedule.push_back(tuning::parse_scheduled_set(text));
    } catch (const std::invalid_argument& e) {
      graph.fail("set_at", e.what());
    }
  }
  graph.finish();

  if (top.has("hosts")) d.hosts = parse_hosts(top.section("hosts"));

  ConfigSection services = top.section("services");
  d.services = services.keys();
  const std::string known = joined(known_services()) + ", " + joined(tool_services());
  if (d.services.empty()) services.fail("", "lists no service (known: " + known + ")");
  for (const auto& name : d.services) {
    if (!lists_in(known_services(), name) && !is_tool_service(name)) services.fail(name, "unknown service (known: " + known + ")");
  }
  auto settings_of = [&](ConfigSection& s, const std::string& name) {
    // A tool has no loop: a realtime: key there is unknown (finish() says so).
    if (!is_tool_service(name)) d.settings[name].realtime = parse_realtime(s.section("realtime"));
    if (s.has("dds")) {
      d.settings[name].vendor = s.choice("dds", "cyclonedds", {"cyclonedds", "fastdds"}) == "fastdds"
                                    ? transport::Vendor::fastdds
                                    : transport::Vendor::cyclonedds;
    } else {
      (void)s.text("dds", "");
    }
    std::string& host = d.settings[name].host;
    host = s.text("host", "");
    if (!lists_in(d.services, name)) return;
    if (d.hosts.empty()) {
      if (!host.empty()) s.fail("host", "names host '" + host + "' but the file has no hosts: section");
    } else if (host.empty() && d.hosts.size() == 1) {
      host = d.hosts.front().name;
    } else if (host.empty()) {
      s.fail("host", "missing: with several hosts every service says where it runs");
    } else if (find_host(d, host) == nullptr) {
      std::vector<std::string> names;
      for (const auto& h : d.hosts) names.push_back(h.name);
      s.fail("host", "unknown host '" + host + "' (hosts: " + joined(names) + ")");
    }
  };

  ConfigSection sim = services.section("sim");
  c.plant = sim.choice("plant", "rigid3", {"rigid3", "tilt4"}) == "tilt4" ? nodes::PlantKind::tilt4
                                                                           : nodes::PlantKind::rigid3;
  if (const std::string params = sim.text("params", ""); !params.empty()) {
    const PlantParams p = load_plant_params(resolve(path, params));
    if ((p.model == ModelKind::tilt4) != (c.plant == nodes::PlantKind::tilt4)) {
      sim.fail("params", "holds a parameter set for the other model than services.sim.plant");
    }
    c.rigid3 = p.rigid3;
    c.tilt4 = p.tilt4;
    c.twin = p.effects;
  }
  c.substeps = sim.integer("substeps", 1, 1, 1000);
  settings_of(sim, "sim");
  sim.finish();

  ConfigSection servo = services.section("servo");
  // A built-in name, or plugin:NAME with the plugin's configuration in controller_config (docs/controllers.md).
  const std::string controller = servo.text("controller", "vimfc");
  const auto choice = nodes::controller_choice(controller);
  if (!choice) {
    servo.fail("controller", "unknown controller '" + controller + "' (known: " + nodes::controller_choices() + ")");
  }
  c.controller = choice->kind;
  c.controller_plugin = choice->plugin;
  c.controller_config = servo.yaml_text("controller_config", "");
  if (!c.controller_config.empty() && c.controller != nodes::ControllerKind::plugin) {
    servo.fail("controller_config", "configures a controller plugin: set controller: plugin:NAME or remove it");
  }
  // The configured values of live parameters keep to their declared bounds (docs/parameters.md);
  // 0 keeps its meaning "the servo's default" (5 A; none for ideal).
  c.current_limit = servo.number("current_limit", 0.0, 0.0, declared(tuning::servo_table(), "current_limit").max);
  if (c.current_limit > 0.0 && c.current_limit < declared(tuning::servo_table(), "current_limit").min) {
    servo.fail("current_limit", "out_of_bounds: below " + tuning::format_value(declared(tuning::servo_table(), "current_limit").min) +
                                    " A (docs/parameters.md); 0 for the default");
  }
  d.sample_timeout_periods = servo.integer("sample_timeout", 20, 1, 100000);
  settings_of(servo, "servo");
  servo.finish();

  ConfigSection sup = services.section("supervisor");
  d.supervisor_sample_timeout_periods = sup.integer("sample_timeout", 0, 0, 100000);
  settings_of(sup, "supervisor");
  sup.finish();

  ConfigSection logger = services.section("logger");
  d.log_path = logger.text("out", "run.db");
  d.log_overwrite = logger.boolean("overwrite", false);
  settings_of(logger, "logger");
  logger.finish();

  ConfigSection bridge = services.section("bridge");
  d.bridge_config = resolve(path, bridge.text("config", ""));
  if (lists_in(d.services, "bridge") && d.bridge_config.empty()) {
    bridge.fail("config", "the bridge needs its device configuration file (e.g. deploy/bridge-emulated.yaml)");
  }
  settings_of(bridge, "bridge");
  bridge.finish();

  ConfigSection telemetry = services.section("telemetry");
  const tuning::ParamDecl& rate = declared(tuning::telemetry_table(), "rate");
  d.telemetry_rate = telemetry.number("rate", rate.default_value, rate.min, rate.max);
  settings_of(telemetry, "telemetry");
  telemetry.finish();

  ConfigSection dashboard = services.section("dashboard");
  d.dashboard = parse_dashboard(dashboard, path);
  settings_of(dashboard, "dashboard");
  dashboard.finish();

  // The configured tunables and the schedule once the whole file is read (controller, current
  // limit): refused before any process starts, by the rules a live set obeys.
  if (const auto r = nodes::configured_refusal(c, lists_in(d.services, "supervisor"), lists_in(d.services, "servo")))
    services.fail(r->service, r->message);
  // A controller plugin is found, loaded and configured as the supervisor will do it (ABI, its
  // configuration, its lead), so a missing or broken one is refused before any process starts.
  if (c.controller == nodes::ControllerKind::plugin && lists_in(d.services, "supervisor")) {
    try {
      (void)nodes::load_controller_plugin(nodes::supervisor_node_config(c));
    } catch (const ControllerLoadError& e) {
      servo.fail("controller", e.what());
    }
  }
  {
    tuning::ParamValues v = tuning::telemetry_table().defaults();
    v[tuning::telemetry_param::rate] = d.telemetry_rate;
    tuning::Context loop;
    loop.sample_period = 1.0 / d.simulation.rate;
    if (const tuning::Verdict r = tuning::validate_configured(tuning::telemetry_table(), v, loop); !r.ok())
      telemetry.fail("rate", r.message());
  }
  try {
    nodes::validate_schedule(c);
  } catch (const std::invalid_argument& e) {
    graph.fail("set_at", e.what());
  }
  check_placement(d, services);
  check_secured_vendor(d);
  top.finish();
  return d;
}

}  // namespace hdrive::service
