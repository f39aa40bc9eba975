// The domain port ranges and the ephemeral-range warning (domain_ports.h).

#include <gtest/gtest.h>

#include "hdrive/transport/domain_ports.h"

namespace hdrive::transport {
namespace {

const PortRange kLinuxDefault{32768, 60999};

TEST(DomainPorts, BlockOfEachDomain) {
  EXPECT_EQ(domain_port_range(0).first, 7400);
  EXPECT_EQ(domain_port_range(0).last, 7649);
  // Domain 213's user unicast port of participant 0 (7400 + 250 d + 11) lies in its block.
  const PortRange d213 = domain_port_range(213);
  EXPECT_LE(d213.first, 7400 + 250 * 213 + 11);
  EXPECT_GE(d213.last, 7400 + 250 * 213 + 11);
  EXPECT_EQ(domain_port_range(214).first, domain_port_range(213).last + 1);
}

TEST(DomainPorts, ParsesTheProcFile) {
  const auto r = parse_port_range("32768\t60999\n");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->first, 32768);
  EXPECT_EQ(r->last, 60999);
  EXPECT_FALSE(parse_port_range("").has_value());
  EXPECT_FALSE(parse_port_range("60999 32768").has_value());
  EXPECT_FALSE(parse_port_range("1 2 3").has_value());
  EXPECT_FALSE(parse_port_range("0 70000").has_value());
}

// Every domain's warning against the port-by-port overlap, with Linux's default range: the
// domains whose block touches 32768..60999 are exactly 101..214.
TEST(DomainPorts, WarnsExactlyForDomainsInTheRange) {
  for (int d = 0; d <= 232; ++d) {
    bool in_range = false;
    for (int port = 7400 + 250 * d; port < 7400 + 250 * (d + 1); ++port) in_range |= port >= 32768 && port <= 60999;
    EXPECT_EQ(!ephemeral_overlap_warning(d, kLinuxDefault).empty(), in_range) << "domain " << d;
  }
  EXPECT_TRUE(ephemeral_overlap_warning(100, kLinuxDefault).empty());
  EXPECT_FALSE(ephemeral_overlap_warning(101, kLinuxDefault).empty());
  EXPECT_FALSE(ephemeral_overlap_warning(214, kLinuxDefault).empty());
  EXPECT_TRUE(ephemeral_overlap_warning(215, kLinuxDefault).empty());
}

TEST(DomainPorts, WarningSaysWhatToDo) {
  const std::string w = ephemeral_overlap_warning(213, kLinuxDefault);
  EXPECT_NE(w.find("domain 213: its DDS ports 60650-60899"), std::string::npos) << w;
  EXPECT_NE(w.find("ephemeral port range 32768-60999"), std::string::npos) << w;
  EXPECT_NE(w.find("use a domain <= 100 or a domain >= 215"), std::string::npos) << w;
  EXPECT_NE(w.find("net.ipv4.ip_local_reserved_ports=60650-60899"), std::string::npos) << w;
  // A range that covers every domain leaves no safe domain to name.
  const std::string all = ephemeral_overlap_warning(0, PortRange{1024, 65535});
  EXPECT_NE(all.find("use another domain"), std::string::npos) << all;
}

}  // namespace
}  // namespace hdrive::transport
