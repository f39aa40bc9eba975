// hosts: and placement validation of the deployment file (docs/deployment.md "Validation").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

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
  struct Case {
    const char* name;
    std::string text;
    const char* key;
    const char* words;
  };
  const Case cases[] = {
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
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.name, c.text);
    EXPECT_NE(e.find("hdrive-mh-" + std::string(c.name) + ".yaml"), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << c.name << ": " << e;
  }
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
