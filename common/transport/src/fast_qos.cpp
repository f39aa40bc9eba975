// The four QoS profiles as Fast DDS 2.9 DataWriter/DataReader QoS, with the same policies as the
// Cyclone profiles (cyclone_qos.cpp, docs/transport.md). Fast DDS defaults differ from Cyclone's
// (readers default to best-effort, reliable heartbeats every 3 s), so every policy that matters
// for matching or repair is set explicitly.

#include "fast_detail.h"

#include <algorithm>

namespace hdrive::transport::detail::fast {

namespace {

using eprosima::fastrtps::Duration_t;

Duration_t seconds(double s) { return Duration_t(s); }

struct Common {
  dds::ReliabilityQosPolicy reliability;
  dds::HistoryQosPolicy history;
  dds::DurabilityQosPolicy durability;
  dds::LivelinessQosPolicy liveliness;
  dds::DeadlineQosPolicy deadline;
  dds::DataSharingQosPolicy data_sharing;
};

Common common(QosProfile profile, const QosSettings& s, bool data_sharing) {
  Common c;
  c.liveliness.kind = dds::AUTOMATIC_LIVELINESS_QOS;
  c.liveliness.lease_duration = eprosima::fastrtps::c_TimeInfinite;
  c.liveliness.announcement_period = eprosima::fastrtps::c_TimeInfinite;
  c.deadline.period = eprosima::fastrtps::c_TimeInfinite;
  c.durability.kind = dds::VOLATILE_DURABILITY_QOS;
  c.reliability.kind = dds::RELIABLE_RELIABILITY_QOS;
  c.reliability.max_blocking_time = seconds(0.010);
  c.history.kind = dds::KEEP_LAST_HISTORY_QOS;
  switch (profile) {
    case QosProfile::fast_path:
      c.history.depth = s.fast_path_depth;
      break;
    case QosProfile::supervision:
      c.history.depth = 1;
      c.durability.kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      c.liveliness.lease_duration = seconds(s.supervision_lease);
      c.liveliness.announcement_period = seconds(s.supervision_lease / 4.0);
      c.deadline.period = seconds(s.supervision_deadline);
      break;
    case QosProfile::command:
      c.history.kind = dds::KEEP_ALL_HISTORY_QOS;
      c.reliability.max_blocking_time = seconds(s.command_max_blocking);
      break;
    case QosProfile::telemetry:
      c.reliability.kind = dds::BEST_EFFORT_RELIABILITY_QOS;
      c.history.depth = s.telemetry_depth;
      break;
  }
  if (data_sharing && profile_uses_shm(profile)) c.data_sharing.automatic();
  else c.data_sharing.off();
  return c;
}

// The policies shared by writers and readers.
template <class Q>
Q apply(const Common& c, Q q) {
  q.reliability() = c.reliability;
  q.history() = c.history;
  q.durability() = c.durability;
  q.liveliness() = c.liveliness;
  q.deadline() = c.deadline;
  q.data_sharing() = c.data_sharing;
  return q;
}

}  // namespace

bool profile_uses_shm(QosProfile profile) noexcept {
  return profile == QosProfile::fast_path || profile == QosProfile::telemetry;
}

dds::DataWriterQos writer_qos(QosProfile profile, const QosSettings& s, bool data_sharing) {
  dds::DataWriterQos q = apply(common(profile, s, data_sharing), dds::DATAWRITER_QOS_DEFAULT);
  // Repair UDP losses within ~0.1 s like Cyclone, not Fast DDS's default 3 s heartbeat.
  q.reliable_writer_qos().times.heartbeatPeriod = seconds(0.1);
  // Over data-sharing a reader takes from the writer's own pool, sized by the writer's history:
  // a reader that lags by more than that loses samples whatever its own depth. Fast-path writers
  // keep far more than a paced lockstep logger may lag (fast_path_depth - 2, graph_wiring.h).
  if (q.data_sharing().kind() != dds::OFF && profile == QosProfile::fast_path)
    q.history().depth = std::max(q.history().depth, kDataSharingFastPathDepth);
  return q;
}

dds::DataReaderQos reader_qos(QosProfile profile, const QosSettings& s, bool data_sharing) {
  return apply(common(profile, s, data_sharing), dds::DATAREADER_QOS_DEFAULT);
}

}  // namespace hdrive::transport::detail::fast
