/* A third-party subscriber in plain C: Cyclone DDS 0.10 dds_* calls and the idlc-generated
 * types of idl/hdrive.idl only (no hdrive transport layer). Subscribes to
 * hdrive/supervisor_telemetry with the telemetry QoS a third-party reader must request
 * (docs/topics.md): best-effort, KEEP_LAST 8, volatile, default partition.
 *
 *   hdrive-interop-cyclone-sub DOMAIN COUNT TIMEOUT_S
 * HDRIVE_INTEROP_TOPIC=telemetry subscribes to hdrive/telemetry (Telemetry) instead;
 * HDRIVE_INTEROP_TOPIC=measured_state or servo_telemetry to a per-cycle fast-path topic, and
 * checks the values of every sample: seq strictly increasing, every float finite, measured
 * t = seq * HDRIVE_INTEROP_PERIOD (the simulator's clock, to 1e-9 s) and source = sim, servo
 * currents within HDRIVE_INTEROP_CURRENT_LIMIT; a sample failing a check counts in "bad=";
 * HDRIVE_INTEROP_RELIABLE=1 requests RELIABLE, which a telemetry writer cannot offer (the
 * incompatible-QoS case: no sample arrives, the hdrive writer must report it).
 * Discovery comes from CYCLONEDDS_URI (e.g. loopback peers). Prints "samples=N last_seq=S" and
 * exits 0 when COUNT samples arrived within TIMEOUT_S seconds, 1 otherwise, 2 on DDS errors. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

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
  const int measured = which != NULL && strcmp(which, "measured_state") == 0;
  const int servo = which != NULL && strcmp(which, "servo_telemetry") == 0;
  const char* period_text = getenv("HDRIVE_INTEROP_PERIOD");
  const char* limit_text = getenv("HDRIVE_INTEROP_CURRENT_LIMIT");
  const double period = period_text != NULL ? strtod(period_text, NULL) : 5e-4;
  const double current_limit = limit_text != NULL ? strtod(limit_text, NULL) : 5.0;
  const char* reliable = getenv("HDRIVE_INTEROP_RELIABLE");
  const dds_entity_t topic =
      viewer     ? dds_create_topic(participant, &hdrive_msg_Telemetry_desc, "hdrive/telemetry", NULL, NULL)
      : measured ? dds_create_topic(participant, &hdrive_msg_MeasuredState_desc, "hdrive/measured_state", NULL, NULL)
      : servo    ? dds_create_topic(participant, &hdrive_msg_ServoTelemetry_desc, "hdrive/servo_telemetry", NULL, NULL)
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
  long samples = 0, bad = 0;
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
      } else if (measured) {
        const hdrive_msg_MeasuredState* s = ptrs[i];
        const int ok = (samples == 0 || s->seq > last_seq) && fabs(s->t - (double)s->seq * period) < 1e-9 &&
                       s->source == hdrive_msg_PLANT_SOURCE_SIM && isfinite(s->x) && isfinite(s->y1) && isfinite(s->y2) &&
                       isfinite(s->theta) && isfinite(s->x_dot) && isfinite(s->y1_dot) && isfinite(s->y2_dot) &&
                       isfinite(s->theta_dot);
        bad += !ok;
        last_seq = (unsigned long long)s->seq;
      } else if (servo) {
        const hdrive_msg_ServoTelemetry* s = ptrs[i];
        const int ok = (samples == 0 || s->seq > last_seq) && isfinite(s->t) && isfinite(s->e_x) && isfinite(s->e_y1) &&
                       isfinite(s->e_y2) && fabs(s->i_x) <= current_limit && fabs(s->i_y1) <= current_limit &&
                       fabs(s->i_y2) <= current_limit;
        bad += !ok;
        last_seq = (unsigned long long)s->seq;
      } else {
        const hdrive_msg_SupervisorTelemetry* s = ptrs[i];
        last_seq = (unsigned long long)s->seq;
      }
      ++samples;
    }
    if (n > 0) dds_return_loan(reader, ptrs, n);
  }
  printf("samples=%ld last_seq=%llu bad=%ld\n", samples, last_seq, bad);
  dds_delete(participant);
  return samples >= want && bad == 0 ? 0 : 1;
}
