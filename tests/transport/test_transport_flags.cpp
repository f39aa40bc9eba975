// The transport flags as options of a program's cli::ArgParser (add_transport_flags): each flag
// parsed, a bad value refused with exit code 2 and a message naming the flag, the precedence
// file < environment < flags, and --help listing them.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/transport/transport_config.h"

namespace hdrive::transport {
namespace {

struct Parsed {
  cli::ParseOutcome outcome;
  TransportFlags flags;
  double rate = 0.0;  // a program option beside the transport flags
  std::vector<std::string> rest;
  std::string err;    // what the parser printed on stderr
  std::string out;    // ... and on stdout
};

Parsed parse(std::vector<std::string> args, bool config_file_flag = false) {
  Parsed r;
  cli::ArgParser p("prog", "a program with transport flags");
  p.option("rate", &r.rate, "HZ", "a program option");
  p.remaining("ARG", &r.rest, "anything");
  add_transport_flags(p, r.flags, config_file_flag);
  std::vector<const char*> argv{"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  r.outcome = p.parse(static_cast<int>(argv.size()), argv.data());
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

TEST(TransportFlags, EveryFlagIsParsedInAnyPositionAmongTheOptions) {
  const Parsed r = parse({"--rate", "5", "--domain", "9", "x", "--partition", "rig2", "--interface", "lo", "--peer", "p1",
                          "--multicast", "off", "--shm=off", "--peer", "p2", "--roudi-socket", "/run/r", "--dds", "fastdds",
                          "--discovery-server", "127.0.0.1:11811", "--security-dir", "/sec", "--identity", "servo_2", "y"});
  ASSERT_TRUE(r.outcome.run) << r.err;
  EXPECT_EQ(r.rate, 5.0);
  EXPECT_EQ(r.rest, (std::vector<std::string>{"x", "y"}));
  TransportConfig c;
  c.peers = {"configured"};
  r.flags.apply(c);
  EXPECT_EQ(c.domain, 9u);
  EXPECT_EQ(c.partition, "rig2");
  EXPECT_EQ(c.network_interface, "lo");
  EXPECT_EQ(c.peers, (std::vector<std::string>{"p1", "p2"}));  // the flags replace the configured list
  EXPECT_FALSE(c.multicast);
  EXPECT_EQ(c.shm, ShmMode::off);
  EXPECT_EQ(c.roudi_socket, "/run/r");
  EXPECT_EQ(c.vendor, Vendor::fastdds);
  EXPECT_EQ(c.discovery_server, "127.0.0.1:11811");
  EXPECT_EQ(c.security.dir, "/sec");
  EXPECT_EQ(c.security.identity, "servo_2");
  // Passed on as given (hdrive launch forwards them to its services).
  EXPECT_EQ(r.flags.args(), (std::vector<std::string>{"--domain", "9", "--partition", "rig2", "--interface", "lo", "--peer", "p1",
                                                     "--multicast", "off", "--shm", "off", "--peer", "p2", "--roudi-socket",
                                                     "/run/r", "--dds", "fastdds", "--discovery-server", "127.0.0.1:11811",
                                                     "--security-dir", "/sec", "--identity", "servo_2"}));
  EXPECT_TRUE(r.flags.has("--shm"));
  EXPECT_FALSE(r.flags.has("--transport-config"));
}

TEST(TransportFlags, ABadValueIsRefusedWithExitCode2AndAMessageNamingTheFlag) {
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--domain", "233"}, "prog: option '--domain': expected a domain id 0..232, got '233'"},
      {{"--domain", "seven"}, "prog: option '--domain': expected a domain id 0..232, got 'seven'"},
      {{"--shm", "sometimes"}, "prog: option '--shm': expected on|off|auto, got 'sometimes'"},
      {{"--multicast", "maybe"}, "prog: option '--multicast': expected on|off, got 'maybe'"},
      {{"--dds", "opendds"}, "prog: option '--dds': expected cyclonedds|fastdds|memory, got 'opendds'"},
      {{"--partition", "a<b"}, "prog: option '--partition': must not contain <>&\"'"},
      {{"--peer", "h\"1"}, "prog: option '--peer': bad peer 'h\"1'"},
      {{"--discovery-server", "host"}, "prog: option '--discovery-server': expected ADDR:PORT (e.g. 127.0.0.1:11811), got 'host'"},
      {{"--identity", "a/b"}, "prog: option '--identity': expected a name of letters, digits, '_' and '-', got 'a/b'"},
      {{"--roudi-socket", ""}, "prog: option '--roudi-socket': must not be empty"},
      {{"--rate", "1", "--domain"}, "prog: option '--domain' needs a value N"},
  };
  for (const auto& c : cases) {
    const Parsed r = parse(c.args);
    EXPECT_FALSE(r.outcome.run) << c.message;
    EXPECT_EQ(r.outcome.exit_code, 2) << c.message;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << "got: " << r.err;
  }
}

TEST(TransportFlags, SettingsThatMustAgreeAreCheckedAfterTheFileAndTheEnvironment) {
  // Each alone is valid; together with security on, shm on is refused, naming the command line.
  const Parsed r = parse({"--security-dir", "/sec", "--shm", "on"});
  ASSERT_TRUE(r.outcome.run) << r.err;
  TransportConfig c;
  try {
    r.flags.apply(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), "command line");
    EXPECT_EQ(e.key(), "transport.shm");
  }
}

TEST(TransportFlags, PrecedenceIsFileThenEnvironmentThenFlags) {
  const std::string file = testing::TempDir() + "transport_flags.yaml";
  std::ofstream(file) << "transport:\n  domain: 3\n  partition: from_file\n  interface: lo\n  peers: [f1]\n";
  ::setenv("HDRIVE_DOMAIN", "4", 1);
  ::setenv("HDRIVE_PARTITION", "from_env", 1);
  ::setenv("HDRIVE_PEERS", "e1,e2", 1);
  const Parsed r = parse({"--transport-config", file, "--domain", "5"}, /*config_file_flag=*/true);
  ASSERT_TRUE(r.outcome.run) << r.err;
  const TransportConfig c = r.flags.resolve();
  const Parsed without = parse({"--transport-config", file}, true);
  const TransportConfig e = without.flags.resolve();
  ::unsetenv("HDRIVE_DOMAIN");
  ::unsetenv("HDRIVE_PARTITION");
  ::unsetenv("HDRIVE_PEERS");
  EXPECT_EQ(c.domain, 5u);               // flag over environment over file
  EXPECT_EQ(c.partition, "from_env");    // environment over file
  EXPECT_EQ(c.network_interface, "lo");  // file
  EXPECT_EQ(c.peers, (std::vector<std::string>{"e1", "e2"}));
  EXPECT_EQ(e.domain, 4u);
  const Parsed peers = parse({"--peer", "c1"});
  TransportConfig from_env;
  from_env.peers = {"e1", "e2"};
  peers.flags.apply(from_env);
  EXPECT_EQ(from_env.peers, std::vector<std::string>{"c1"});
}

TEST(TransportFlags, TransportConfigIsAnOptionOnlyWhereRegistered) {
  const Parsed service = parse({"--transport-config", "x.yaml"});
  EXPECT_EQ(service.outcome.exit_code, 2);
  EXPECT_NE(service.err.find("unknown option '--transport-config'"), std::string::npos) << service.err;
  const Parsed tool = parse({"--transport-config", "/nonexistent/x.yaml"}, true);
  ASSERT_TRUE(tool.outcome.run);
  try {
    (void)tool.flags.resolve();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: (file): cannot open file");
  }
}

TEST(TransportFlags, HelpListsEveryFlagInItsOwnSection) {
  const Parsed r = parse({"--help"}, true);
  EXPECT_FALSE(r.outcome.run);
  EXPECT_EQ(r.outcome.exit_code, 0);
  const std::size_t section = r.out.find("\ntransport options");
  ASSERT_NE(section, std::string::npos) << r.out;
  EXPECT_LT(r.out.find("--rate HZ"), section);  // the program's own options first
  for (const char* line : {"--transport-config FILE", "--domain N", "--partition P", "--interface IF", "--peer ADDR",
                           "--multicast on|off", "--shm on|off|auto", "--roudi-socket PATH", "--dds cyclonedds|fastdds|memory",
                           "--discovery-server ADDR:PORT", "--security-dir DIR", "--identity NAME"}) {
    EXPECT_GT(r.out.find(std::string("  ") + line + "\n"), section) << line << " in\n" << r.out;
  }
  // Each flag's text is its key's meaning, with the key and the variable.
  EXPECT_NE(r.out.find("DDS domain id (UDP port block 7400 + 250 d); 0..232 (0..230 with security) (transport.domain, HDRIVE_DOMAIN)"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace hdrive::transport
