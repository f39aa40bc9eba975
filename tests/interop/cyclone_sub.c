/* A third-party subscriber in plain C: Cyclone DDS 0.10 dds_* calls and the idlc-generated
 * types of idl/hdrive.idl only (no hdrive transport layer). Subscribes to
 * hdrive/supervisor_telemetry with the telemetry QoS a third-party reader must request
 * (docs/topics.md): best-effort, KEEP_LAST 8, volatile, default partition.
 *
 *   hdrive-interop-cyclone-sub DOMAIN COUNT TIMEOUT_S
 * HDRIVE_INTEROP_TOPIC=telemetry subscribes to hdrive/telemetry (Telemetry) instead;
 * HDRIVE_INTEROP_RELIABLE=1 requests RELIABLE, which a telemetry writer cannot offer (the
 * incompatible-QoS case: no sample arrives, the hdrive writer must report it).
 * Discovery comes from CYCLONEDDS_URI (e.g. loopback peers). Prints "samples=N last_seq=S" and
 * exits 0 when COUNT samples arrived within TIMEOUT_S seconds, 1 otherwise, 2 on DDS errors. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "hdrive.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const long want = strtol(argv[2], NULL, 10);
  const double timeout = strtod(argv[3], NULL);
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return 2;
  const char* which = getenv("HDRIVE_INTEROP_TOPIC");
  const int viewer = which != NULL && strcmp(which, "telemetry") == 0;
  const char* reliable = getenv("HDRIVE_INTEROP_RELIABLE");
  const dds_entity_t topic =
      viewer ? dds_create_topic(participant, &hdrive_msg_Telemetry_desc, "hdrive/telemetry", NULL, NULL)
             : dds_create_topic(participant, &hdrive_msg_SupervisorTelemetry_desc, "hdrive/supervisor_telemetry", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  if (reliable != NULL && strcmp(reliable, "1") == 0) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (topic < 0 || reader < 0) return 2;
  printf("ready=1\n");
  fflush(stdout);
  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, cond, 0);
  const dds_time_t end = dds_time() + (dds_duration_t)(timeout * 1e9);
  long samples = 0;
  unsigned long long last_seq = 0;
  while (samples < want && dds_time() < end) {
    dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(100));
    void* ptrs[8] = {NULL};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(reader, ptrs, infos, 8, 8);  /* NULL buffers: loaned */
    for (dds_return_t i = 0; i < n && samples < want; ++i) { /* counts exactly COUNT */
      if (!infos[i].valid_data) continue;
      if (viewer) {
        const hdrive_msg_Telemetry* s = ptrs[i];
        last_seq = (unsigned long long)s->seq;
      } else {
        const hdrive_msg_SupervisorTelemetry* s = ptrs[i];
        last_seq = (unsigned long long)s->seq;
      }
      ++samples;
    }
    if (n > 0) dds_return_loan(reader, ptrs, n);
  }
  printf("samples=%ld last_seq=%llu\n", samples, last_seq);
  dds_delete(participant);
  return samples >= want ? 0 : 1;
}
