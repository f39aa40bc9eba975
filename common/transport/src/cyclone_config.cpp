// Cyclone DDS XML generated from TransportConfig (see cyclone_config.h, docs/transport.md).

#include "hdrive/transport/cyclone_config.h"

#include <arpa/inet.h>

#include <sstream>

#include "hdrive/transport/security.h"

namespace hdrive::transport {

namespace {

bool is_ip_address(const std::string& s) {
  in_addr a4{};
  in6_addr a6{};
  return inet_pton(AF_INET, s.c_str(), &a4) == 1 || inet_pton(AF_INET6, s.c_str(), &a6) == 1;
}

// The builtin plugins of Debian's Cyclone DDS 0.10 (package libcyclonedds0), outside the loader's path.
constexpr const char* kPluginDir = "/usr/lib/x86_64-linux-gnu/libddsc0debian/";

void security_xml(std::ostringstream& x, const SecurityConfig& s) {
  const SecurityFiles f = security_files(s);
  auto lib = [&](const char* name, const char* kind) {
    x << "<Library path=\"" << kPluginDir << "libdds_security_" << name << ".so\" initFunction=\"init_" << kind
      << "\" finalizeFunction=\"finalize_" << kind << "\"/>";
  };
  x << "<Security><Authentication>";
  lib("auth", "authentication");
  x << "<IdentityCertificate>file:" << f.certificate << "</IdentityCertificate><IdentityCA>file:" << f.identity_ca
    << "</IdentityCA><PrivateKey>file:" << f.private_key << "</PrivateKey></Authentication><Cryptographic>";
  lib("crypto", "crypto");
  x << "</Cryptographic><AccessControl>";
  lib("ac", "access_control");
  x << "<Governance>file:" << f.governance << "</Governance><PermissionsCA>file:" << f.permissions_ca
    << "</PermissionsCA><Permissions>file:" << f.permissions << "</Permissions></AccessControl></Security>";
}

}  // namespace

std::string cyclone_config_xml(const TransportConfig& c, bool shm_enabled) {
  std::ostringstream x;
  x << "<CycloneDDS><Domain id=\"any\"><General>";
  if (!c.network_interface.empty()) {
    x << "<Interfaces><NetworkInterface " << (is_ip_address(c.network_interface) ? "address" : "name") << "=\""
      << c.network_interface << "\"/></Interfaces>";
  }
  x << "<AllowMulticast>" << (c.multicast ? "default" : "false") << "</AllowMulticast></General>";
  x << "<Discovery>";
  if (!c.peers.empty()) {
    // Unicast discovery: peers are probed on the ports of participant indices 0..Max.
    x << "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers>";
    for (const auto& p : c.peers) x << "<Peer address=\"" << p << "\"/>";
    x << "</Peers>";
  }
  x << "</Discovery>";
  x << "<SharedMemory><Enable>" << (shm_enabled ? "true" : "false") << "</Enable>";
  if (shm_enabled) x << "<LogLevel>" << c.shm_log_level << "</LogLevel>";
  x << "</SharedMemory>";
  if (c.security.enabled()) security_xml(x, c.security);
  x << "</Domain></CycloneDDS>";
  return x.str();
}

}  // namespace hdrive::transport
