#pragma once
// The Cyclone DDS XML configuration generated from a TransportConfig (passed to
// dds_create_domain, so the user's CYCLONEDDS_URI does not change hdrive's behaviour).

#include <string>

#include "hdrive/transport/transport_config.h"

namespace hdrive::transport {

/// XML for one domain: interface, multicast, unicast peers (with automatic participant indices),
/// the SharedMemory element (enabled only when `shm_enabled`), and with transport.security the
/// Security element (builtin plugins, file: URIs of the identity's files, security.h).
std::string cyclone_config_xml(const TransportConfig& config, bool shm_enabled);

}  // namespace hdrive::transport
