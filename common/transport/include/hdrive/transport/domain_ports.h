#pragma once
// The UDP ports of a DDS domain (RTPS 2.x well-known port mapping, the default of both vendors)
// and their overlap with the kernel's ephemeral port range. A socket bound to port 0 gets its
// port from that range, so it can take one of a domain's well-known ports; both vendors open
// those with SO_REUSEPORT, and datagrams of one domain then reach a participant of another.
// Seen here: two tests on domains 213 and 214 at once, one received the other's samples.

#include <optional>
#include <string>

namespace hdrive::transport {

struct PortRange {
  int first = 0;
  int last = 0;  // inclusive
  bool overlaps(const PortRange& o) const noexcept { return first <= o.last && o.first <= last; }
};

/// The ports domain `domain` may use: PB + DG * domain .. + DG - 1 (PB 7400, DG 250; RTPS 2.3
/// section 9.6.1.1): discovery and user traffic, multicast and every participant index.
PortRange domain_port_range(int domain) noexcept;

/// Parses /proc/sys/net/ipv4/ip_local_port_range ("32768\t60999\n"); nullopt if unreadable.
std::optional<PortRange> parse_port_range(const std::string& text) noexcept;

/// This machine's ephemeral port range, nullopt where /proc does not say.
std::optional<PortRange> ephemeral_port_range() noexcept;

/// Empty when `domain`'s ports lie outside `ephemeral`; otherwise a warning that says what can
/// happen and what to do (a domain <= 100 or >= 215 with Linux's default range, or reserving the
/// ports with net.ipv4.ip_local_reserved_ports).
std::string ephemeral_overlap_warning(int domain, const PortRange& ephemeral);

}  // namespace hdrive::transport
