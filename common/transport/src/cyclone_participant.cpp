// Cyclone participant: the domain created from the generated XML (shared by the participants of
// this process on it), publisher and subscriber in the partition, topics on demand.

#include <map>
#include <string>
#include <mutex>

#include "cyclone_detail.h"
#include "hdrive/transport/cyclone_config.h"
#include "hdrive/transport/participant.h"
#include "match_monitor.h"

namespace hdrive::transport::detail {

namespace {

// Domains created by this process with dds_create_domain, shared by the participants on them.
// A second participant on a domain reuses the first one's configuration.
struct DomainRef {
  dds_entity_t domain = 0;
  int users = 0;
  std::string security;  // "dir/identity" of its DDS Security identity, "" = none
};

std::string security_key(const TransportConfig& c) {
  return c.security.enabled() ? c.security.dir + "/" + c.security.identity : std::string();
}
std::mutex g_domains_mutex;
std::map<std::uint32_t, DomainRef> g_domains;

void acquire_domain(const TransportConfig& c) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(c.domain);
  if (it != g_domains.end()) {
    // One Cyclone domain has one security identity: a second one would silently be the first.
    if (it->second.security != security_key(c))
      throw TransportError("a second participant on domain " + std::to_string(c.domain) + " in this process with another DDS "
                           "Security identity ('" + security_key(c) + "' vs '" + it->second.security + "'): Cyclone DDS "
                           "shares one configuration per domain and process");
    ++it->second.users;
    return;
  }
  const std::string xml = cyclone_config_xml(c, false);
  const dds_entity_t d = dds_create_domain(c.domain, xml.c_str());
  if (d < 0) throw TransportError(dds_error(("creating DDS domain " + std::to_string(c.domain) + " from configuration " + xml).c_str(), d));
  g_domains[c.domain] = DomainRef{d, 1, security_key(c)};
}

void release_domain(std::uint32_t domain) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(domain);
  if (it == g_domains.end()) return;
  if (--it->second.users == 0) {
    dds_delete(it->second.domain);
    g_domains.erase(it);
  }
}

}  // namespace

CycloneParticipant::CycloneParticipant(const TransportConfig& config, const std::string& iox_token) : config_(config) {
  if (!config_.discovery_server.empty())
    throw TransportError("transport.discovery_server is set but dds is cyclonedds: Cyclone DDS cannot be a Fast DDS Discovery "
                         "Server client; use peers, or dds: fastdds");
  acquire_domain(config_);
  if (!iox_token.empty()) monitor_ = std::make_unique<MatchMonitor>();
  dds_qos_t* pq = dds_create_qos();
  if (!iox_token.empty()) dds_qset_userdata(pq, iox_token.data(), iox_token.size());
  participant_ = dds_create_participant(config_.domain, pq, nullptr);
  dds_delete_qos(pq);
  if (participant_ < 0) {
    monitor_.reset();
    release_domain(config_.domain);
    throw TransportError(dds_error(config_.security.enabled()
                                       ? ("creating DDS participant with DDS Security identity " + security_key(config_) +
                                          " (its files passed hdrive's checks; is the permissions' subject_name the certificate's?)")
                                             .c_str()
                                       : "creating DDS participant",
                                   participant_));
  }
  dds_qos_t* q = dds_create_qos();
  if (!config_.partition.empty()) {
    const char* parts[] = {config_.partition.c_str()};
    dds_qset_partition(q, 1, parts);
  }
  publisher_ = dds_create_publisher(participant_, q, nullptr);
  subscriber_ = dds_create_subscriber(participant_, q, nullptr);
  dds_delete_qos(q);
  if (publisher_ < 0 || subscriber_ < 0) {
    monitor_.reset();
    dds_delete(participant_);
    release_domain(config_.domain);
    throw TransportError("creating DDS publisher/subscriber failed");
  }
}

CycloneParticipant::~CycloneParticipant() {
  monitor_.reset();
  dds_delete(participant_);
  release_domain(config_.domain);
}

std::unique_ptr<WriterBackend> CycloneParticipant::make_writer(const WriterSpec& spec) {
  return std::make_unique<CycloneWriter>(*this, spec);
}

std::unique_ptr<ReaderBackend> CycloneParticipant::make_reader(const ReaderSpec& spec) {
  return std::make_unique<CycloneReader>(*this, spec);
}

dds_entity_t CycloneParticipant::topic(std::size_t index) {
  if (index >= kTopics.size()) throw TransportError("unknown topic index " + std::to_string(index));
  if (topics_[index] > 0) return topics_[index];
  const TopicInfo& info = kTopics[index];
  const dds_topic_descriptor_t& desc = descriptor(index);
  if (info.type_name != desc.m_typename)
    throw TransportError("topic table and descriptors disagree for " + std::string(info.name) + ": " + std::string(info.type_name) +
                         " vs " + desc.m_typename);
  const std::string name(info.name);
  const dds_entity_t t = dds_create_topic(participant_, &desc, name.c_str(), nullptr, nullptr);
  if (t < 0) throw TransportError(dds_error(("creating topic " + name).c_str(), t));
  topics_[index] = t;
  return t;
}

std::unique_ptr<ParticipantBackend> make_cyclone_participant(const TransportConfig& config, const std::string& iox_token) {
  return std::make_unique<CycloneParticipant>(config, iox_token);
}

}  // namespace hdrive::transport::detail
