// Domain port ranges and the ephemeral-range check (domain_ports.h).

#include "hdrive/transport/domain_ports.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace hdrive::transport {

namespace {
constexpr int kPortBase = 7400;   // PB
constexpr int kDomainGain = 250;  // DG
}  // namespace

PortRange domain_port_range(int domain) noexcept {
  const int first = kPortBase + kDomainGain * domain;
  return {first, first + kDomainGain - 1};
}

std::optional<PortRange> parse_port_range(const std::string& text) noexcept {
  int first = 0;
  int last = 0;
  char tail = 0;
  const int n = std::sscanf(text.c_str(), "%d %d %c", &first, &last, &tail);
  if (n != 2 || first < 1 || last > 65535 || first > last) return std::nullopt;
  return PortRange{first, last};
}

std::optional<PortRange> ephemeral_port_range() noexcept {
  try {
    std::ifstream f("/proc/sys/net/ipv4/ip_local_port_range");
    if (!f) return std::nullopt;
    std::stringstream ss;
    ss << f.rdbuf();
    return parse_port_range(ss.str());
  } catch (...) {
    return std::nullopt;
  }
}

std::string ephemeral_overlap_warning(int domain, const PortRange& ephemeral) {
  const PortRange ports = domain_port_range(domain);
  if (!ports.overlaps(ephemeral)) return {};
  const auto range = [](const PortRange& r) { return std::to_string(r.first) + "-" + std::to_string(r.last); };
  // The safe domains for this range: those whose whole block ends below it or starts above it.
  const int below = (ephemeral.first - kPortBase) / kDomainGain - 1;
  const int above = (ephemeral.last + 1 - kPortBase + kDomainGain - 1) / kDomainGain;
  std::string safe;
  if (below >= 0) safe += "a domain <= " + std::to_string(below);
  if (above <= 232) safe += std::string(safe.empty() ? "" : " or ") + "a domain >= " + std::to_string(above);
  return "domain " + std::to_string(domain) + ": its DDS ports " + range(ports) +
         " lie in this machine's ephemeral port range " + range(ephemeral) +
         " (net.ipv4.ip_local_port_range), so another socket can take one of them and receive this "
         "domain's traffic; use " + (safe.empty() ? std::string("another domain") : safe) +
         ", or reserve the ports (sysctl net.ipv4.ip_local_reserved_ports=" + range(ports) + ")";
}

}  // namespace hdrive::transport
