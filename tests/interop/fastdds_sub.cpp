// A third-party subscriber in C++: Fast DDS 2.9 DDS-layer calls and the fastddsgen-generated
// types of idl/hdrive.idl only (no hdrive transport layer). Subscribes to
// hdrive/supervisor_telemetry with the telemetry QoS a third-party reader must request
// (docs/topics.md): best-effort, KEEP_LAST 8, volatile, default partition.
//
//   hdrive-interop-fastdds-sub DOMAIN COUNT TIMEOUT_S [PEER [INTERFACE_ADDR]]
// Discovery: UDPv4 with PEER (e.g. 127.0.0.1) as initial peer when given, else Fast DDS
// defaults; HDRIVE_INTEROP_TOPIC=telemetry subscribes to hdrive/telemetry (Telemetry) instead,
// HDRIVE_INTEROP_RELIABLE=1 requests RELIABLE (incompatible with the telemetry writers); INTERFACE_ADDR restricts UDP to that interface (127.0.0.1 on loopback, where
// Fast DDS would otherwise announce only its non-loopback addresses). No type information is sent (Cyclone 0.10.2 would refuse it). Prints
// "samples=N last_seq=S"; exit 0 when COUNT samples arrived within TIMEOUT_S, 1 otherwise.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "fastdds/hdrivePubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s DOMAIN COUNT TIMEOUT_S [PEER]\n", argv[0]);
    return 2;
  }
  const auto domain = static_cast<fdds::DomainId_t>(std::strtoul(argv[1], nullptr, 10));
  const long want = std::strtol(argv[2], nullptr, 10);
  const double timeout = std::strtod(argv[3], nullptr);

  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (argc > 5) udp->interfaceWhiteList.push_back(argv[5]);
  pq.transport().user_transports.push_back(udp);
  if (argc > 4) {
    for (std::uint32_t i = 0; i < 16; ++i) {  // the well-known unicast discovery ports of indices 0..15
      eprosima::fastrtps::rtps::Locator_t peer;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, argv[4]);
      peer.port = 7400 + 250 * static_cast<std::uint32_t>(domain) + 10 + 2 * i;
      pq.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
  }
  fdds::DomainParticipant* participant = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, pq);
  if (participant == nullptr) return 2;
  const char* which = std::getenv("HDRIVE_INTEROP_TOPIC");
  const bool viewer = which != nullptr && std::strcmp(which, "telemetry") == 0;
  const char* reliable = std::getenv("HDRIVE_INTEROP_RELIABLE");
  fdds::TypeSupport type(viewer ? static_cast<fdds::TopicDataType*>(new hdrive::msg::TelemetryPubSubType())
                                : new hdrive::msg::SupervisorTelemetryPubSubType());
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  type.register_type(participant);
  fdds::Topic* topic = participant->create_topic(viewer ? "hdrive/telemetry" : "hdrive/supervisor_telemetry", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  const bool want_reliable = reliable != nullptr && std::strcmp(reliable, "1") == 0;
  rq.reliability().kind = want_reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 8;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  fdds::DataReader* reader = topic && subscriber ? subscriber->create_datareader(topic, rq) : nullptr;
  if (reader == nullptr) return 2;
  std::printf("ready=1\n");
  std::fflush(stdout);

  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  long samples = 0;
  unsigned long long last_seq = 0;
  hdrive::msg::SupervisorTelemetry s;
  hdrive::msg::Telemetry v;
  fdds::SampleInfo info;
  while (samples < want && std::chrono::steady_clock::now() < end) {
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100000000))) continue;
    while (samples < want &&  // counts exactly COUNT
           reader->take_next_sample(viewer ? static_cast<void*>(&v) : static_cast<void*>(&s), &info) ==
               ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      last_seq = viewer ? v.seq() : s.seq();
      ++samples;
    }
  }
  std::printf("samples=%ld last_seq=%llu\n", samples, last_seq);
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return samples >= want ? 0 : 1;
}
