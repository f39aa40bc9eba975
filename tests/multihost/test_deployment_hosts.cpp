// hosts: and placement validation of the deployment file (docs/deployment.md "Validation").
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hdrive/service/config_section.h"
#include "hdrive/service/deployment.h"

namespace hdrive::service {
namespace {

const std::string kHosts =
    "transport: {multicast: false}\n"
    "hosts:\n"
    "  rig: {address: 10.80.0.1, interface: lab0}\n"
    "  control: {address: 10.80.0.2, roudi: none}\n"
    "  desk: {address: 10.80.0.3, roudi: none}\n";

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("hdrive-mh-" + name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

/// The error message of loading `text`, or "" when it loads.
std::string error_of(const std::string& name, const std::string& text) {
  try {
    (void)load_deployment(write(name, text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// A file refused at load: its error names the file, `key` and `words`.
struct Refused {
  const char* name;
  std::string text;
  const char* key;
  const char* words;
};
void expect_refused(const std::vector<Refused>& cases) {
  for (const auto& c : cases) {
    const std::string e = error_of(c.name, c.text);
    EXPECT_NE(e.find("hdrive-mh-" + std::string(c.name) + ".yaml"), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << c.name << ": " << e;
  }
}

TEST(DeploymentHosts, PlacementPeersAndHostSettings) {
  const auto d = load_deployment(write("ok", kHosts +
                                                 "services:\n  sim: {host: rig}\n  servo: {host: rig}\n"
                                                 "  supervisor: {host: control}\n  logger: {host: desk}\n"));
  ASSERT_EQ(d.hosts.size(), 3u);
  EXPECT_EQ(services_on(d, "rig"), (std::vector<std::string>{"sim", "servo"}));
  EXPECT_EQ(services_on(d, "control"), (std::vector<std::string>{"supervisor"}));
  EXPECT_EQ(services_on(d, "").size(), 4u);
  const auto servo = transport_for(d, "servo");
  EXPECT_EQ(servo.network_interface, "lab0");
  EXPECT_EQ(servo.shm, transport::ShmMode::automatic);
  EXPECT_EQ(servo.peers, (std::vector<std::string>{"10.80.0.1", "10.80.0.2", "10.80.0.3"}));
  EXPECT_EQ(transport_for(d, "supervisor").shm, transport::ShmMode::off);  // roudi: none
  EXPECT_THROW((void)services_on(d, "lab"), ConfigError);
}

TEST(DeploymentHosts, TheRemoteSupervisorWaitsLongerForSamplesThanTheServo) {
  for (const char* file : {"/deploy/lab-hosts.yaml", "/deploy/lab-hosts-ds.yaml"}) {
    const auto d = load_deployment(std::string(HDRIVE_SOURCE_DIR) + file);
    EXPECT_EQ(d.sample_timeout_periods, 20) << file;
    EXPECT_EQ(d.supervisor_sample_timeout_periods, 200) << file;
  }
  const auto local = load_deployment(std::string(HDRIVE_SOURCE_DIR) + "/deploy/sim-graph.yaml");
  EXPECT_EQ(local.supervisor_sample_timeout_periods, 0);  // the servo's
}

TEST(DeploymentHosts, DiscoveryServerClientsGetNoHostPeerList) {
  const auto d = load_deployment(std::string(HDRIVE_SOURCE_DIR) + "/deploy/lab-hosts-ds.yaml");
  for (const char* name : {"sim", "servo", "supervisor", "logger"}) {
    const auto t = transport_for(d, name);
    EXPECT_EQ(t.vendor, transport::Vendor::fastdds) << name;
    EXPECT_EQ(t.discovery_server, "10.80.0.2:11811") << name;
    EXPECT_TRUE(t.peers.empty()) << name;  // the server, not the hosts' addresses, finds the others
  }
}

TEST(DeploymentHosts, OldFilesWithoutHostsStillLoad) {
  const auto d = load_deployment(std::string(HDRIVE_SOURCE_DIR) + "/deploy/sim-graph.yaml");
  EXPECT_TRUE(d.hosts.empty());
  EXPECT_EQ(services_on(d, "").size(), d.services.size());
  EXPECT_EQ(transport_for(d, "servo").peers, d.transport.peers);
  // The shipped real-time settings: the loop chain on CPU 1; in lockstep the supervisor on CPU 0.
  EXPECT_EQ(d.settings.at("supervisor").realtime.cpus, (std::vector<int>{1}));
  EXPECT_EQ(d.settings.at("supervisor").realtime.lockstep_cpus, (std::vector<int>{0}));
  EXPECT_TRUE(d.settings.at("servo").realtime.lockstep_cpus.empty());
}

TEST(DeploymentHosts, ClearErrors) {
  expect_refused({
      {"unknown-host", kHosts + "services:\n  sim: {host: lab}\n", "services.sim.host", "unknown host 'lab'"},
      {"missing-host", kHosts + "services:\n  sim: {host: rig}\n  logger: {}\n", "services.logger.host", "missing"},
      {"no-hosts", "services:\n  sim: {host: rig}\n", "services.sim.host", "no hosts: section"},
      {"unknown-service", kHosts + "services:\n  simulator: {host: rig}\n", "services", "unknown service"},
      {"servo-away", kHosts + "services:\n  sim: {host: rig}\n  servo: {host: control}\n", "services.servo.host",
       "graph.fast_path: network"},
      {"two-sources", kHosts + "services:\n  sim: {host: rig}\n  bridge: {host: desk, config: x.yaml}\n",
       "services.bridge.host", "both plant sources"},
      {"shm-no-roudi", "hosts:\n  rig: {shm: on, roudi: none}\nservices:\n  sim: {}\n", "hosts.rig.shm", "roudi"},
      {"global-shm-no-roudi", "transport: {shm: on}\n" + kHosts.substr(kHosts.find("hosts:")) +
                                  "services:\n  sim: {host: rig}\n  supervisor: {host: control}\n",
       "hosts.control.roudi", "shared memory"},
      {"bad-roudi", "hosts:\n  rig: {roudi: maybe}\nservices:\n  sim: {}\n", "hosts.rig.roudi", ""},
      {"bad-host-key", "hosts:\n  rig: {adress: 1.2.3.4}\nservices:\n  sim: {}\n", "adress", ""},
  });
  // The accepted variants of the rejected ones.
  EXPECT_EQ(error_of("servo-network", kHosts + "graph: {fast_path: network}\nservices:\n  sim: {host: rig}\n"
                                               "  servo: {host: control}\n"),
            "");
  EXPECT_EQ(error_of("one-host-default", "hosts:\n  rig: {}\nservices:\n  sim: {}\n  servo: {}\n"), "");
}

}  // namespace
}  // namespace hdrive::service

namespace hdrive::service {
namespace {

// graph.set_at (issue 13): parsed as hdrive simulate --set-at, validated once the whole file is
// read (here: the ideal controller's servo, whose limit no IO-law current reaches), refusals
// naming the key and the rule; configured live parameters keep to the tables' bounds.
TEST(DeploymentTuning, SetAtScheduleAndLiveParameterBounds) {
  const std::string base = "services:\n  sim: {}\n  servo: {controller: ideal}\n  supervisor: {}\n";
  const auto d = load_deployment(write("set-at", "graph: {set_at: ['2000:supervisor.k0=80', '10:servo.current_limit=20']}\n" + base));
  ASSERT_EQ(d.simulation.schedule.size(), 2u);
  EXPECT_EQ(d.simulation.schedule[0].sample, 2000u);
  EXPECT_EQ(d.simulation.schedule[0].name, "k0");
  EXPECT_EQ(d.simulation.schedule[1].value, 20.0);
  const std::string hurwitz = error_of("set-at-k0", "graph: {set_at: ['2000:supervisor.k0=0']}\n" + base);
  EXPECT_NE(hurwitz.find("graph.set_at"), std::string::npos) << hurwitz;
  EXPECT_NE(hurwitz.find("not_hurwitz"), std::string::npos) << hurwitz;
  const std::string vimfc = error_of("set-at-limit", "graph: {set_at: ['10:servo.current_limit=20']}\n"
                                                     "services:\n  sim: {}\n  servo: {current_limit: 5}\n");
  EXPECT_NE(vimfc.find("above_hardware_limit"), std::string::npos) << vimfc;
  EXPECT_NE(error_of("set-at-form", "graph: {set_at: ['2000supervisor.k0']}\n" + base).find("K:SERVICE.NAME=VALUE"),
            std::string::npos);
  EXPECT_NE(error_of("limit", "services:\n  servo: {current_limit: 60}\n").find("current_limit"), std::string::npos);
  EXPECT_NE(error_of("rate", "services:\n  telemetry: {rate: 0.5}\n").find("rate"), std::string::npos);
}

// services.servo.controller: a built-in name or plugin:NAME with its controller_config
// (docs/controllers.md). The plugin is loaded and configured at load, as the supervisor will do
// it (the example is built into bin/../lib/hdrive/controllers, where the loader looks from here).
TEST(DeploymentController, BuiltinOrPluginWithItsConfiguration) {
  const auto d = load_deployment(write("plugin", "services:\n  sim: {}\n  servo: {controller: 'plugin:vimfc_example', "
                                                 "controller_config: '{k0: 80, k1: 1600}'}\n  supervisor: {}\n"));
  EXPECT_EQ(d.simulation.controller, nodes::ControllerKind::plugin);
  EXPECT_EQ(d.simulation.controller_plugin, "vimfc_example");
  EXPECT_EQ(d.simulation.controller_config, "{k0: 80, k1: 1600}");
  EXPECT_EQ(nodes::controller_label(d.simulation), "plugin:vimfc_example");
  // A mapping is handed on as YAML text.
  const auto m = load_deployment(write("plugin-map", "services:\n  sim: {}\n  servo:\n    controller: plugin:vimfc_example\n"
                                                     "    controller_config:\n      k0: 80\n      k1: 1600\n  supervisor: {}\n"));
  EXPECT_EQ(m.simulation.controller_config, "k0: 80\nk1: 1600");
  const std::string unknown = error_of("bogus", "services:\n  servo: {controller: bogus}\n");
  EXPECT_NE(unknown.find("services.servo.controller"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("plugin:NAME"), std::string::npos) << unknown;
  const std::string builtin = error_of("config-builtin", "services:\n  servo: {controller: vimfc, controller_config: '{k0: 1}'}\n");
  EXPECT_NE(builtin.find("services.servo.controller_config"), std::string::npos) << builtin;
  const std::string missing = error_of("missing", "services:\n  servo: {controller: 'plugin:no_such'}\n  supervisor: {}\n");
  EXPECT_NE(missing.find("services.servo.controller"), std::string::npos) << missing;
  EXPECT_NE(missing.find("libhdrive_controller_no_such.so not found"), std::string::npos) << missing;
  const std::string refused = error_of("refused", "services:\n  servo: {controller: 'plugin:vimfc_example', "
                                                  "controller_config: '{k0: -1}'}\n  supervisor: {}\n");
  EXPECT_NE(refused.find("refused its configuration: vimfc_example: k0 = -1"), std::string::npos) << refused;
}

// The configuration through the rules a live set obeys, not only the bounds (issue 13): at
// 500 Hz no servo design meets the default 30 Hz crossover (fs/20), so the file is refused at
// load, naming the servo and the rule, before a servo process would fail its design at start.
// The ideal controller runs no servo loop: the same rate is accepted for it.
TEST(DeploymentTuning, ConfiguredValuesObeyTheRulesOfALiveSet) {
  const std::string e = error_of("design-rate", "graph: {rate: 500}\nservices:\n  sim: {}\n  servo: {}\n  supervisor: {}\n");
  EXPECT_NE(e.find("services.servo"), std::string::npos) << e;
  EXPECT_NE(e.find("no_servo_design"), std::string::npos) << e;
  EXPECT_EQ(error_of("design-rate-ideal", "graph: {rate: 500}\nservices:\n  sim: {}\n  servo: {controller: ideal}\n  supervisor: {}\n"), "");
  EXPECT_EQ(error_of("design-rate-ok", "graph: {rate: 1000}\nservices:\n  sim: {}\n  servo: {}\n  supervisor: {}\n"), "");
  const std::string t = error_of("telemetry-rate", "graph: {rate: 500}\nservices:\n  sim: {}\n  telemetry: {rate: 800}\n");
  EXPECT_NE(t.find("services.telemetry.rate"), std::string::npos) << t;
  EXPECT_NE(t.find("above_loop_rate"), std::string::npos) << t;
}

}  // namespace
}  // namespace hdrive::service

namespace hdrive::service {
namespace {

void expect_settings(const DashboardSettings& got, const DashboardSettings& want) {
  EXPECT_EQ(got.bind, want.bind);
  EXPECT_EQ(got.port, want.port);
  EXPECT_EQ(got.token, want.token);
  EXPECT_EQ(got.read_only, want.read_only);
  EXPECT_EQ(got.client_queue, want.client_queue);
  EXPECT_EQ(got.client_sndbuf, want.client_sndbuf);
  EXPECT_EQ(got.history, want.history);
  EXPECT_EQ(got.ack_timeout, want.ack_timeout);
  EXPECT_EQ(got.web, want.web);
}

// services.dashboard: hdrive dashboard's options from the file, its refusal off loopback without
// a token, its placement like any service's, and its transport (UDP, an operator's identity).
TEST(DeploymentDashboard, OptionsDefaultsAndPlacement) {
  const std::string graph = "services:\n  sim: {}\n  servo: {}\n  supervisor: {}\n";
  const auto plain = load_deployment(write("dash-default", graph + "  dashboard: {}\n"));
  EXPECT_EQ(plain.services.back(), "dashboard");
  expect_settings(plain.dashboard, {});  // the subcommand's defaults (hdrive dashboard --help)
  // Not a service binary, nor a service's DDS identity (hdrive security init lists those).
  EXPECT_EQ(std::count(known_services().begin(), known_services().end(), "dashboard"), 0);
  EXPECT_TRUE(is_tool_service("dashboard"));
  EXPECT_FALSE(is_tool_service("servo"));

  const auto token_path = std::filesystem::temp_directory_path() / "hdrive-mh-dash-token";
  std::ofstream(token_path) << "s3cret\n";
  const auto d = load_deployment(write("dash-keys", graph +
                                                        "  dashboard: {bind: 0.0.0.0, port: 0, token_file: hdrive-mh-dash-token, "
                                                        "read_only: true, client_queue: 64, client_sndbuf: 8192, history: 5, "
                                                        "ack_timeout: 2, web: /srv/page}\n"));
  // The token from beside the file, its trailing newline dropped.
  expect_settings(d.dashboard, {"0.0.0.0", 0, "s3cret", true, 64, 8192, 5.0, 2.0, "/srv/page"});
  EXPECT_EQ(load_deployment(write("dash-token", graph + "  dashboard: {bind: '::', token: t}\n")).dashboard.token, "t");
  const auto shipped = load_deployment(std::string(HDRIVE_SOURCE_DIR) + "/deploy/sim-dashboard.yaml");
  EXPECT_EQ(shipped.services.back(), "dashboard");
  EXPECT_EQ(shipped.dashboard.bind, "127.0.0.1");
  EXPECT_EQ(shipped.dashboard.port, 8080);

  const auto lab = load_deployment(write("dash-hosts", "transport: {multicast: false, shm: auto, domain: 9, partition: lab}\n" +
                                                           kHosts.substr(kHosts.find("hosts:")) +
                                                           "services:\n  sim: {host: rig}\n  servo: {host: rig}\n"
                                                           "  supervisor: {host: control}\n  dashboard: {host: desk}\n"));
  EXPECT_EQ(services_on(lab, "desk"), (std::vector<std::string>{"dashboard"}));
  const auto t = transport_for(lab, "dashboard");
  EXPECT_EQ(t.domain, 9u);
  EXPECT_EQ(t.partition, "lab");
  EXPECT_EQ(t.peers, (std::vector<std::string>{"10.80.0.1", "10.80.0.2", "10.80.0.3"}));
  EXPECT_EQ(t.shm, transport::ShmMode::off);  // UDP as every operator tool, even where shm is on
  EXPECT_EQ(transport_for(lab, "servo").shm, transport::ShmMode::automatic);
}

TEST(DeploymentDashboard, RefusedConfigurationsNameTheKey) {
  const std::string graph = "services:\n  sim: {}\n";
  expect_refused({
      {"dash-open", graph + "  dashboard: {bind: 0.0.0.0}\n", "services.dashboard.bind", "token"},
      {"dash-open6", graph + "  dashboard: {bind: '::'}\n", "services.dashboard.bind", "reachable from other hosts"},
      {"dash-lan", graph + "  dashboard: {bind: 10.80.0.3, token: ''}\n", "services.dashboard.bind", "token"},
      {"dash-realtime", graph + "  dashboard: {realtime: {policy: fifo}}\n", "services.dashboard.realtime", "unknown key"},
      {"dash-typo", graph + "  dashboard: {read-only: true}\n", "services.dashboard.read-only", "unknown key"},
      {"dash-port", graph + "  dashboard: {port: 70000}\n", "services.dashboard.port", ""},
      {"dash-queue", graph + "  dashboard: {client_queue: 1}\n", "services.dashboard.client_queue", ""},
      {"dash-both", graph + "  dashboard: {token: a, token_file: /etc/hostname}\n", "services.dashboard.token_file", "both"},
      {"dash-no-file", graph + "  dashboard: {token_file: /nonexistent/hdrive-token}\n", "services.dashboard.token_file",
       "cannot read"},
      {"dash-no-host", kHosts + "services:\n  sim: {host: rig}\n  dashboard: {}\n", "services.dashboard.host", "missing"},
      {"dash-bad-host", kHosts + "services:\n  sim: {host: rig}\n  dashboard: {host: lab}\n", "services.dashboard.host",
       "unknown host 'lab'"},
      {"dash-unknown-service", "services:\n  dashbord: {}\n", "services", "known: sim, servo, supervisor, logger, bridge, telemetry, dashboard"},
  });
  const auto empty = std::filesystem::temp_directory_path() / "hdrive-mh-dash-empty-token";
  std::ofstream(empty) << "\n";
  const std::string e = error_of("dash-empty-file", graph + "  dashboard: {token_file: " + empty.string() + "}\n");
  EXPECT_NE(e.find("services.dashboard.token_file"), std::string::npos) << e;
  EXPECT_NE(e.find("is empty"), std::string::npos) << e;
}

TEST(DeploymentDashboard, LoopbackIsThisHostOnly) {
  for (const char* a : {"localhost", "127.0.0.1", "127.1.2.3", "::1"}) EXPECT_TRUE(is_loopback_address(a)) << a;
  for (const char* a : {"0.0.0.0", "::", "10.80.0.3", "128.0.0.1", "::ffff:127.0.0.1", "", "lab-pc", "127.0.0.1 "})
    EXPECT_FALSE(is_loopback_address(a)) << a;
}

}  // namespace
}  // namespace hdrive::service
