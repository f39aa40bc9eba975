// Unit tests of the transport configuration: YAML section, environment, flags, generated XML
// (the flags' registration on a parser: test_transport_flags.cpp).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <string>

#include "hdrive/transport/cyclone_config.h"
#include "hdrive/transport/participant.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::transport {
namespace {

TransportConfig parse(const std::string& yaml) { return parse_transport_section(YAML::Load(yaml)["transport"], "test.yaml"); }

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TransportConfig, ParsesEveryKey) {
  const TransportConfig c = parse(
      "transport:\n  domain: 17\n  partition: rig2\n  interface: lo\n  multicast: false\n  peers: [127.0.0.1, host2]\n"
      "  shm: on\n  shm_log_level: error\n  roudi: {socket: /run/roudi, config: /etc/r.toml}\n"
      "  qos: {fast_path_depth: 4, telemetry_depth: 16, supervision_deadline: 0.25, supervision_lease: 2, command_max_blocking: 0.5}\n");
  EXPECT_EQ(c.domain, 17u);
  EXPECT_EQ(c.partition, "rig2");
  EXPECT_EQ(c.network_interface, "lo");
  EXPECT_FALSE(c.multicast);
  ASSERT_EQ(c.peers.size(), 2u);
  EXPECT_EQ(c.peers[1], "host2");
  EXPECT_EQ(c.shm, ShmMode::on);
  EXPECT_EQ(c.shm_log_level, "error");
  EXPECT_EQ(c.roudi_socket, "/run/roudi");
  EXPECT_EQ(c.roudi_config, "/etc/r.toml");
  EXPECT_EQ(c.qos.fast_path_depth, 4);
  EXPECT_EQ(c.qos.telemetry_depth, 16);
  EXPECT_DOUBLE_EQ(c.qos.supervision_deadline, 0.25);
  EXPECT_DOUBLE_EQ(c.qos.supervision_lease, 2.0);
  EXPECT_DOUBLE_EQ(c.qos.command_max_blocking, 0.5);
}

TEST(TransportConfig, EmptySectionGivesDefaults) {
  const TransportConfig c = parse("transport: {}\n");
  const TransportConfig d;
  EXPECT_EQ(c.domain, d.domain);
  EXPECT_EQ(c.shm, ShmMode::automatic);
  EXPECT_TRUE(c.multicast);
}

TEST(TransportConfig, ErrorsNameFileKeyAndProblem) {
  EXPECT_EQ(error_of("transport:\n  domian: 1\n").rfind("test.yaml: transport.domian: unknown key (line 2)", 0), 0u);
  EXPECT_EQ(error_of("transport:\n  qos: {depth: 1}\n").rfind("test.yaml: transport.qos.depth: unknown key", 0), 0u);
  EXPECT_EQ(error_of("transport:\n  domain: -1\n"), "test.yaml: transport.domain: expected a domain id 0..232, got '-1'");
  EXPECT_EQ(error_of("transport:\n  domain: 233\n"), "test.yaml: transport.domain: expected a domain id 0..232, got '233'");
  EXPECT_EQ(error_of("transport:\n  shm: yes please\n"), "test.yaml: transport.shm: expected on|off|auto, got 'yes please'");
  EXPECT_EQ(error_of("transport:\n  peers: 127.0.0.1\n"),
            "test.yaml: transport.peers: expected a list of addresses, got '127.0.0.1' (line 2)");
  EXPECT_EQ(error_of("transport:\n  qos: {fast_path_depth: 1025}\n"),
            "test.yaml: transport.qos.fast_path_depth: must be 1..1024");
  EXPECT_EQ(error_of("transport:\n  qos: {supervision_lease: 0}\n"),
            "test.yaml: transport.qos.supervision_lease: must be in (0, 3600) s");
  EXPECT_EQ(error_of("transport:\n  partition: a<b\n"), "test.yaml: transport.partition: must not contain <>&\"'");
}

TEST(TransportConfig, MissingFileIsNamed) {
  try {
    load_transport_config("/nonexistent/x.yaml");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/x.yaml");
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: (file): cannot open file");
  }
}

TEST(TransportConfig, EnvironmentOverrides) {
  ::setenv("HDRIVE_DOMAIN", "33", 1);
  ::setenv("HDRIVE_SHM", "on", 1);
  ::setenv("HDRIVE_PEERS", "h1,,h2", 1);
  TransportConfig c;
  apply_transport_environment(c);
  ::unsetenv("HDRIVE_DOMAIN");
  ::unsetenv("HDRIVE_SHM");
  ::unsetenv("HDRIVE_PEERS");
  EXPECT_EQ(c.domain, 33u);
  EXPECT_EQ(c.shm, ShmMode::on);
  EXPECT_EQ(c.peers, (std::vector<std::string>{"h1", "h2"}));
}

TEST(CycloneConfig, XmlReflectsTheConfiguration) {
  TransportConfig c;
  c.network_interface = "127.0.0.1";
  c.multicast = false;
  c.peers = {"127.0.0.1"};
  const std::string on = cyclone_config_xml(c, true);
  EXPECT_NE(on.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(on.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(on.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(on.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(on.find("<SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel>"), std::string::npos);
  c.network_interface = "eth0";
  c.peers.clear();
  const std::string off = cyclone_config_xml(c, false);
  EXPECT_NE(off.find("<NetworkInterface name=\"eth0\"/>"), std::string::npos);
  EXPECT_EQ(off.find("<Peers>"), std::string::npos);
  EXPECT_NE(off.find("<SharedMemory><Enable>false</Enable></SharedMemory>"), std::string::npos);
}

TEST(TransportConfig, VendorFromFileEnvironmentAndFlags) {
  EXPECT_EQ(TransportConfig{}.vendor, Vendor::cyclonedds);
  const TransportConfig f = parse("transport:\n  dds: fastdds\n  discovery_server: 127.0.0.1:11811\n");
  EXPECT_EQ(f.vendor, Vendor::fastdds);
  EXPECT_EQ(f.discovery_server, "127.0.0.1:11811");
  EXPECT_THROW(parse("transport:\n  dds: opendds\n"), ConfigError);
  EXPECT_THROW(parse("transport:\n  dds: fastdds\n  discovery_server: 127.0.0.1\n"), ConfigError);
  ::setenv("HDRIVE_DDS", "fastdds", 1);
  TransportConfig e;
  apply_transport_environment(e);
  ::unsetenv("HDRIVE_DDS");
  EXPECT_EQ(e.vendor, Vendor::fastdds);
  TransportFlags flags;
  flags.given = {{"--dds", "cyclonedds"}};  // as add_transport_flags collects them (test_transport_flags.cpp)
  flags.apply(e);
  EXPECT_EQ(e.vendor, Vendor::cyclonedds);
  TransportConfig cyclone_with_server;
  cyclone_with_server.discovery_server = "127.0.0.1:11811";
  EXPECT_THROW(Participant p(cyclone_with_server), TransportError);  // Cyclone cannot be a client
}

/// Every field a `transport:` section can set, as text (for comparing two configurations).
std::string fields(const TransportConfig& c) {
  std::string peers;
  for (const auto& p : c.peers) peers += p + ",";
  return std::to_string(c.domain) + "|" + c.partition + "|" + c.network_interface + "|" + std::to_string(c.multicast) + "|" +
         peers + "|" + std::string(shm_mode_name(c.shm)) + "|" + c.roudi_socket + "|" + c.roudi_config + "|" +
         c.shm_log_level + "|" + std::to_string(c.qos.fast_path_depth) + "|" + std::to_string(c.qos.telemetry_depth) + "|" +
         std::to_string(c.qos.supervision_deadline) + "|" + std::to_string(c.qos.supervision_lease) + "|" +
         std::to_string(c.qos.command_max_blocking) + "|" + std::string(vendor_name(c.vendor)) + "|" + c.discovery_server +
         "|" + c.security.dir + "|" + c.security.identity;
}

TEST(TransportConfig, EveryDefaultOfTheKeyTableReadsBackAsTheDefault) {
  const std::string defaults = fields(TransportConfig{});
  int checked = 0;
  for (const config::Key& k : transport_keys()) {
    if (k.type == config::Type::map || k.fallback.empty()) continue;
    if (k.name.starts_with("security.")) continue;  // a security: map needs its dir (no default)
    // "qos.telemetry_depth" -> "transport:\n  qos:\n    telemetry_depth: 8\n"
    std::string yaml = "transport:\n", indent = "  ", name(k.name);
    for (std::size_t dot; (dot = name.find('.')) != std::string::npos; indent += "  ") {
      yaml += indent + name.substr(0, dot) + ":\n";
      name = name.substr(dot + 1);
    }
    yaml += indent + name + ": " + std::string(k.fallback) + "\n";
    EXPECT_EQ(fields(parse(yaml)), defaults) << yaml;
    ++checked;
  }
  EXPECT_EQ(checked, 16);  // all keys but security and its two
}

TEST(TransportConfig, UnknownKeysSayDidYouMean) {
  EXPECT_EQ(error_of("transport:\n  domian: 1\n"), "test.yaml: transport.domian: unknown key (line 2); did you mean 'domain'?");
  EXPECT_EQ(error_of("transport:\n  roudi: {sockte: /r}\n"),
            "test.yaml: transport.roudi.sockte: unknown key (line 2); did you mean 'socket'?");
  EXPECT_EQ(error_of("transport:\n  security: {dir: d, identiy: x}\n"),
            "test.yaml: transport.security.identiy: unknown key (line 2); did you mean 'identity'?");
  EXPECT_EQ(error_of("transport:\n  qos: {zz: 1}\n"),
            "test.yaml: transport.qos.zz: unknown key (line 2); known keys: command_max_blocking, fast_path_depth, "
            "supervision_deadline, supervision_lease, telemetry_depth");
  EXPECT_EQ(error_of("transport:\n  security: {identity: x}\n"),
            "test.yaml: transport.security.dir: missing: the folder `hdrive security init` wrote (line 2)");
  EXPECT_EQ(error_of("transport:\n  roudi: /tmp/roudi\n"), "test.yaml: transport.roudi: expected a map, got '/tmp/roudi' (line 2)");
}

}  // namespace
}  // namespace hdrive::transport

