#include "hdrive/service/deployment.h"

#include <filesystem>

#include "hdrive/params/plant_params.h"
#include "hdrive/service/config_section.h"

namespace hdrive::service {
namespace {

runtime::RealtimeConfig parse_realtime(ConfigSection s) {
  runtime::RealtimeConfig rt;
  const std::string policy = s.choice("policy", "other", {"other", "fifo", "rr"});
  rt.policy = runtime::parse_policy(policy);
  rt.priority = s.integer("priority", rt.policy == runtime::SchedPolicy::other ? 0 : 80, 0, 99);
  rt.cpus = s.integers("cpus");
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
  return std::filesystem::exists(beside) ? beside.string() : p;
}

bool lists_in(const std::vector<std::string>& names, const std::string& name) {
  for (const auto& n : names) {
    if (n == name) return true;
  }
  return false;
}

}  // namespace

const std::vector<std::string>& known_services() {
  static const std::vector<std::string> names{"sim", "servo", "supervisor", "logger", "bridge", "telemetry"};
  return names;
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
  sim::SimulationConfig& c = d.simulation;

  ConfigSection graph = top.section("graph");
  c.rate = graph.number("rate", 2000.0, 1.0, 10000.0);
  d.timing = graph.choice("timing", "realtime", {"realtime", "lockstep"}) == "lockstep" ? Timing::lockstep
                                                                                        : Timing::realtime;
  c.experiment = graph.choice("experiment", "periodic", {"periodic", "constant"});
  c.duration = graph.number("duration", 0.0, 0.0, 86400.0);
  d.lockstep_timeout = graph.number("lockstep_timeout", 2.0, 0.01, 60.0);
  graph.finish();

  ConfigSection services = top.section("services");
  d.services = services.keys();
  if (d.services.empty()) services.fail("", "lists no service (known: sim, servo, supervisor, logger, bridge, telemetry)");
  for (const auto& name : d.services) {
    bool known = false;
    for (const auto& k : known_services()) known = known || k == name;
    if (!known) services.fail(name, "unknown service (known: sim, servo, supervisor, logger, bridge, telemetry)");
  }
  auto settings_of = [&](ConfigSection& s, const std::string& name) {
    d.settings[name].realtime = parse_realtime(s.section("realtime"));
    if (s.has("dds")) {
      d.settings[name].vendor = s.choice("dds", "cyclonedds", {"cyclonedds", "fastdds"}) == "fastdds"
                                    ? transport::Vendor::fastdds
                                    : transport::Vendor::cyclonedds;
    } else {
      (void)s.text("dds", "");
    }
  };

  ConfigSection sim = services.section("sim");
  c.plant = sim.choice("plant", "rigid3", {"rigid3", "tilt4"}) == "tilt4" ? sim::PlantKind::tilt4
                                                                           : sim::PlantKind::rigid3;
  if (const std::string params = sim.text("params", ""); !params.empty()) {
    const PlantParams p = load_plant_params(resolve(path, params));
    if ((p.model == ModelKind::tilt4) != (c.plant == sim::PlantKind::tilt4)) {
      sim.fail("params", "holds a parameter set for the other model than services.sim.plant");
    }
    c.rigid3 = p.rigid3;
    c.tilt4 = p.tilt4;
  }
  c.substeps = sim.integer("substeps", 1, 1, 1000);
  settings_of(sim, "sim");
  sim.finish();

  ConfigSection servo = services.section("servo");
  c.controller = servo.choice("controller", "vimfc", {"vimfc", "ideal"}) == "ideal" ? sim::ControllerKind::ideal
                                                                                     : sim::ControllerKind::vimfc;
  c.current_limit = servo.number("current_limit", 0.0, 0.0, 1000.0);
  d.sample_timeout_periods = servo.integer("sample_timeout", 20, 1, 100000);
  settings_of(servo, "servo");
  servo.finish();

  ConfigSection sup = services.section("supervisor");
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
  d.telemetry_rate = telemetry.number("rate", 100.0, 0.1, 1000.0);
  settings_of(telemetry, "telemetry");
  telemetry.finish();

  top.finish();
  return d;
}

}  // namespace hdrive::service
