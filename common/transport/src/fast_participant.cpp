// Fast DDS participant: transports (UDPv4, optional SHM), discovery (multicast, unicast peers,
// Discovery Server client), publisher/subscriber in the partition, topics on demand.

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdio>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "fast_detail.h"
#include "hdrive/transport/domain_ports.h"
#include "hdrive/transport/security.h"

namespace hdrive::transport::detail::fast {

namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

constexpr std::uint32_t kMetaUnicastOffset = 10;  // RTPS well-known ports within the domain's block (domain_ports.h)
constexpr std::uint32_t kParticipantGain = 2;
constexpr std::uint32_t kPeerIndices = 16;   // participant indices probed per peer (0..15)

// An IPv4 address for a host name, an address, or a local interface name (e.g. "lo").
std::string ipv4_of(const std::string& name, bool allow_interface) {
  in_addr a{};
  if (inet_pton(AF_INET, name.c_str(), &a) == 1) return name;
  if (allow_interface) {
    ifaddrs* list = nullptr;
    if (getifaddrs(&list) == 0) {
      std::string found;
      for (ifaddrs* i = list; i != nullptr && found.empty(); i = i->ifa_next) {
        if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET || name != i->ifa_name) continue;
        char buf[INET_ADDRSTRLEN];
        inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
        found = buf;
      }
      freeifaddrs(list);
      if (!found.empty()) return found;
    }
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  if (getaddrinfo(name.c_str(), nullptr, &hints, &res) != 0 || res == nullptr)
    throw TransportError("Fast DDS: cannot resolve '" + name + "' to an IPv4 address");
  char buf[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
  freeaddrinfo(res);
  return buf;
}

Locator_t udp_locator(const std::string& address, std::uint32_t port) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

dds::DomainParticipantQos participant_qos(const TransportConfig& c, bool shm) {
  dds::DomainParticipantQos q = dds::PARTICIPANT_QOS_DEFAULT;
  q.name("hdrive");
  auto& builtin = q.wire_protocol().builtin;
  // Type information is not sent (no -typeobject types, auto-fill off): Cyclone 0.10.2 refuses
  // Fast DDS type-object announcements and would never match.
  builtin.typelookup_config.use_client = false;
  builtin.typelookup_config.use_server = false;
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  std::string local;
  if (!c.network_interface.empty()) {
    local = ipv4_of(c.network_interface, true);
    udp->interfaceWhiteList.push_back(local);
  }
  q.transport().user_transports.push_back(udp);
  if (shm) q.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());

  const auto block = static_cast<std::uint32_t>(domain_port_range(static_cast<int>(c.domain)).first);
  const std::uint32_t meta_base = block + kMetaUnicastOffset;
  if (!c.multicast) {
    // A unicast metatraffic locator disables the default multicast ones; port 0 = the
    // well-known port of this participant's index.
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator(local.empty() ? "0.0.0.0" : local, 0));
  } else if (!c.peers.empty()) {
    builtin.initialPeersList.push_back(udp_locator("239.255.0.1", block));
  }
  for (const std::string& peer : c.peers) {
    const std::string a = ipv4_of(peer, false);
    for (std::uint32_t i = 0; i < kPeerIndices; ++i)
      builtin.initialPeersList.push_back(udp_locator(a, meta_base + kParticipantGain * i));
  }
  if (!c.discovery_server.empty()) {
    const std::size_t colon = c.discovery_server.rfind(':');
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(
        udp_locator(ipv4_of(c.discovery_server.substr(0, colon), false),
                    static_cast<std::uint32_t>(std::stoul(c.discovery_server.substr(colon + 1)))));
    builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
  if (c.security.enabled()) {
    // The builtin plugins (docs/security.md); file:// URIs (Fast DDS refuses file:PATH) of the identity's files.
    const SecurityFiles f = security_files(c.security);
    auto& props = q.properties().properties();
    const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
    const std::string access = "dds.sec.access.builtin.Access-Permissions.";
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back(auth + "identity_ca", "file://" + f.identity_ca);
    props.emplace_back(auth + "identity_certificate", "file://" + f.certificate);
    props.emplace_back(auth + "private_key", "file://" + f.private_key);
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back(access + "permissions_ca", "file://" + f.permissions_ca);
    props.emplace_back(access + "governance", "file://" + f.governance);
    props.emplace_back(access + "permissions", "file://" + f.permissions);
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  return q;
}

}  // namespace

void LocalPeers::add(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) noexcept {
  if (contains(prefix)) return;
  const std::size_t n = count_.load(std::memory_order_relaxed);
  if (n >= kCapacity) return;  // more local participants than ever expected: their DDS copies are then kept
  prefixes_[n] = prefix;
  count_.store(n + 1, std::memory_order_release);
}

bool LocalPeers::contains(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const noexcept {
  const std::size_t n = count_.load(std::memory_order_acquire);
  for (std::size_t i = 0; i < n; ++i) {
    if (prefixes_[i] == prefix) return true;
  }
  return false;
}

bool LocalPeers::contains_handle(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const noexcept {
  return contains(eprosima::fastrtps::rtps::iHandle2GUID(handle).guidPrefix);
}

void State::Discovery::on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  if (s_.iox_token.empty() || info.status != Status::DISCOVERED_PARTICIPANT) return;
  const auto& data = info.info.m_userData.getValue();
  if (data.size() == s_.iox_token.size() && std::equal(data.begin(), data.end(), s_.iox_token.begin()))
    s_.local_peers.add(info.info.m_guid.guidPrefix);
}

std::vector<eprosima::fastrtps::rtps::octet> token_octets(const std::string& token) {
  return {token.begin(), token.end()};
}

std::unique_ptr<State> create_state(const TransportConfig& c, const std::string& iox_token) {
  auto s = std::make_unique<State>();
  // Fast DDS SHM and data-sharing need no daemon; a secured participant uses UDP only, as with
  // Cyclone (data-sharing delivery would bypass the security plugins).
  s->shm = c.shm != ShmMode::off && !c.security.enabled();
  s->iox_token = iox_token;
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos pq0 = participant_qos(c, s->shm);
  if (!iox_token.empty()) pq0.user_data().data_vec(token_octets(iox_token));
  s->participant = factory->create_participant(static_cast<dds::DomainId_t>(c.domain), pq0, &s->discovery,
                                               dds::StatusMask::none());
  if (s->participant == nullptr)
    throw TransportError("Fast DDS: creating the participant on domain " + std::to_string(c.domain) + " failed" +
                         (c.security.enabled() ? " with DDS Security identity " + c.security.dir + "/" + c.security.identity +
                                                     " (its files passed hdrive's checks; is the permissions' subject_name the certificate's?)"
                                               : std::string()));
  if (!iox_token.empty()) s->local_peers.add(s->participant->guid().guidPrefix);  // our own endpoints
  dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
  if (!c.partition.empty()) {
    pq.partition().push_back(c.partition.c_str());
    sq.partition().push_back(c.partition.c_str());
  }
  s->publisher = s->participant->create_publisher(pq);
  s->subscriber = s->participant->create_subscriber(sq);
  if (s->publisher == nullptr || s->subscriber == nullptr) {
    destroy_state(*s);
    throw TransportError("Fast DDS: creating the publisher/subscriber failed");
  }
  return s;
}

void destroy_state(State& s) noexcept {
  if (s.participant == nullptr) return;
  s.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(s.participant);
  s.participant = nullptr;
}

Participant::Participant(const TransportConfig& config, const std::string& iox_token)
    : config_(config), state_(create_state(config, iox_token)) {}

Participant::~Participant() { destroy_state(*state_); }

std::unique_ptr<WriterBackend> Participant::make_writer(const WriterSpec& spec) { return std::make_unique<Writer>(*this, spec); }

std::unique_ptr<ReaderBackend> Participant::make_reader(const ReaderSpec& spec) { return std::make_unique<Reader>(*this, spec); }

dds::Topic* State::topic(std::size_t index) {
  if (index >= kTopics.size()) throw TransportError("unknown topic index " + std::to_string(index));
  if (topics[index] != nullptr) return topics[index];
  const TopicInfo& info = kTopics[index];
  dds::TypeSupport type(type_ops(index).make_type());
  if (type.get_type_name() != info.type_name)
    throw TransportError("topic table and fastddsgen types disagree for " + std::string(info.name) + ": " +
                         std::string(info.type_name) + " vs " + type.get_type_name());
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK)
    throw TransportError("Fast DDS: registering type " + std::string(info.type_name) + " failed");
  topics[index] = participant->create_topic(std::string(info.name), std::string(info.type_name), dds::TOPIC_QOS_DEFAULT);
  if (topics[index] == nullptr) throw TransportError("Fast DDS: creating topic " + std::string(info.name) + " failed");
  return topics[index];
}

bool in_shared_memory_segment(const void* address) {
  if (address == nullptr) return false;
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    std::istringstream in(line);
    std::string range, perms, offset, dev, inode, path;
    in >> range >> perms >> offset >> dev >> inode >> path;
    const std::size_t dash = range.find('-');
    if (dash == std::string::npos) continue;
    const std::uintptr_t lo = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t hi = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (a >= lo && a < hi) return path.rfind("/dev/shm/", 0) == 0;
  }
  return false;
}

}  // namespace hdrive::transport::detail::fast

namespace hdrive::transport::detail {

std::unique_ptr<ParticipantBackend> make_fast_participant(const TransportConfig& config, const std::string& iox_token) {
  return std::make_unique<fast::Participant>(config, iox_token);
}

}  // namespace hdrive::transport::detail
