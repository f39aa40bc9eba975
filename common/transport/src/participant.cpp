// Participant: domain creation from the generated XML, SHM decision, publisher/subscriber.

#include "hdrive/transport/participant.h"

#include <cstdio>
#include <map>
#include <mutex>

#include "cyclone_detail.h"
#include "fast_detail.h"
#include "hdrive/transport/cyclone_config.h"
#include "hdrive/transport/roudi.h"
#include "iox_path.h"
#include "match_monitor.h"

namespace hdrive::transport {

namespace {

// Domains created by this process with dds_create_domain, shared by the participants on them.
// A second participant on a domain reuses the first one's configuration.
struct DomainRef {
  dds_entity_t domain = 0;
  int users = 0;
};
std::mutex g_domains_mutex;
std::map<std::uint32_t, DomainRef> g_domains;

// Cyclone's own iceoryx integration stays off: the fast path uses iceoryx directly (iox_path.h),
// which saves Cyclone's listener-thread hop per delivery.
void acquire_domain(const TransportConfig& c) {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(c.domain);
  if (it != g_domains.end()) {
    ++it->second.users;
    return;
  }
  const std::string xml = cyclone_config_xml(c, false);
  const dds_entity_t d = dds_create_domain(c.domain, xml.c_str());
  if (d < 0) throw TransportError(detail::dds_error(("creating DDS domain " + std::to_string(c.domain) + " from configuration " + xml).c_str(), d));
  g_domains[c.domain] = DomainRef{d, 1};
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

bool decide_shm(const TransportConfig& c) {
  if (c.shm == ShmMode::off) return false;
  if (roudi_reachable(c.roudi_socket)) {
    if (!roudi_stuck(c.roudi_socket)) return true;
    if (c.shm == ShmMode::on) throw TransportError(roudi_stuck_message(c.roudi_socket, c.roudi_config));
    std::fprintf(stderr, "hdrive transport: %s; shm: auto, so running without shared memory (UDP only)\n",
                 roudi_stuck_message(c.roudi_socket, c.roudi_config).c_str());
    return false;
  }
  if (c.shm == ShmMode::on) throw TransportError(roudi_missing_message(c.roudi_socket, c.roudi_config));
  std::fprintf(stderr, "hdrive transport: RouDi is not running (%s); shm: auto, so running without shared memory (UDP only)\n",
               c.roudi_socket.c_str());
  return false;
}

}  // namespace

Participant::Participant(const TransportConfig& config) : config_(config) {
  validate(config_, "transport configuration");
  if (config_.vendor == Vendor::cyclonedds && !config_.discovery_server.empty())
    throw TransportError("transport.discovery_server is set but dds is cyclonedds: Cyclone DDS cannot be a Fast DDS Discovery "
                         "Server client; use peers, or dds: fastdds");
  shm_enabled_ = decide_shm(config_);
  if (shm_enabled_) {
    detail::iox_path::ensure_runtime(config_.shm_log_level);
    iox_token_ = detail::iox_path::local_token(config_.roudi_socket);
    for (std::size_t i = 0; i < kTopics.size(); ++i) {
      if (kTopics[i].profile == QosProfile::fast_path) (void)detail::iox_path::service_of(config_, i);  // partition length
    }
  }
  if (config_.vendor == Vendor::fastdds) {
    fast_ = detail::fast::create_state(config_, iox_token_);
    return;
  }
  acquire_domain(config_);
  if (shm_enabled_) monitor_ = std::make_unique<detail::MatchMonitor>();
  dds_qos_t* pq = dds_create_qos();
  if (!iox_token_.empty()) dds_qset_userdata(pq, iox_token_.data(), iox_token_.size());
  participant_ = dds_create_participant(config_.domain, pq, nullptr);
  dds_delete_qos(pq);
  if (participant_ < 0) {
    release_domain(config_.domain);
    throw TransportError(detail::dds_error("creating DDS participant", participant_));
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
    dds_delete(participant_);
    release_domain(config_.domain);
    throw TransportError("creating DDS publisher/subscriber failed");
  }
}

Participant::~Participant() {
  monitor_.reset();
  if (fast_) {
    detail::fast::destroy_state(*fast_);
    return;
  }
  dds_delete(participant_);
  release_domain(config_.domain);
}

EntityHandle Participant::topic(std::size_t index) {
  if (index >= kTopics.size()) throw TransportError("unknown topic index " + std::to_string(index));
  if (fast_) throw TransportError("Participant::topic() is a Cyclone DDS internal; this participant uses Fast DDS");
  if (topics_[index] > 0) return topics_[index];
  const TopicInfo& info = kTopics[index];
  const dds_topic_descriptor_t& desc = detail::descriptor(index);
  if (info.type_name != desc.m_typename)
    throw TransportError("topic table and descriptors disagree for " + std::string(info.name) + ": " + std::string(info.type_name) +
                         " vs " + desc.m_typename);
  const std::string name(info.name);
  const dds_entity_t t = dds_create_topic(participant_, &desc, name.c_str(), nullptr, nullptr);
  if (t < 0) throw TransportError(detail::dds_error(("creating topic " + name).c_str(), t));
  topics_[index] = t;
  return t;
}

}  // namespace hdrive::transport
