// The four QoS profiles as Cyclone QoS objects (policies documented in qos_profile.h and
// docs/transport.md). Unset policies keep DDS defaults: AUTOMATIC liveliness with an infinite
// lease, infinite deadline, ignorelocal NONE, which SHM requires.

#include "cyclone_detail.h"

#include <cstring>

namespace hdrive::transport::detail {

dds_qos_t* make_qos(QosProfile profile, const QosSettings& s) {
  dds_qos_t* q = dds_create_qos();
  switch (profile) {
    case QosProfile::fast_path:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.fast_path_depth);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::supervision:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, seconds_to_duration(s.supervision_lease));
      dds_qset_deadline(q, seconds_to_duration(s.supervision_deadline));
      break;
    case QosProfile::command:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, seconds_to_duration(s.command_max_blocking));
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::telemetry:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.telemetry_depth);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
  }
  return q;
}

std::string dds_error(const char* what, dds_return_t rc) { return std::string(what) + ": " + dds_strretcode(rc); }

bool has_user_data(const dds_qos_t* qos, const std::string& token) {
  void* value = nullptr;
  std::size_t size = 0;
  if (qos == nullptr || token.empty() || !dds_qget_userdata(qos, &value, &size)) return false;
  const bool same = size == token.size() && value != nullptr && std::memcmp(value, token.data(), size) == 0;
  dds_free(value);
  return same;
}

}  // namespace hdrive::transport::detail
