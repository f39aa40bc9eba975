/* An intruder on the lab network, in plain C: Cyclone DDS 0.10 dds_* calls and the
 * idlc-generated types of idl/hdrive.idl only (no hdrive code). It publishes
 * hdrive/current_command at 2 kHz, as issue 12 describes the attack: enable = 1 and 5 A on every
 * motor, for SECONDS seconds after its writer first matched a reader.
 *
 *   hdrive-interop-cyclone-intruder DOMAIN SECONDS ahead|answer
 *   ahead:  seq and measured_seq far ahead of the servo's (1e9 + n), answering nothing sent;
 *   answer: reads hdrive/measured_state and answers the newest sample with its own seq, as a
 *           sniffing intruder would (measured_seq and t of that sample, seq far ahead).
 * Prints "sent=N answered_from=SEQ" and exits 0 when it published, 1 when no reader matched
 * within 10 s (or, for answer, no sample arrived), 2 on bad usage or DDS errors. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "hdrive.h"

static int wait_for_match(dds_entity_t writer) {
  const dds_time_t end = dds_time() + DDS_SECS(10);
  dds_publication_matched_status_t st;
  while (dds_time() < end) {
    if (dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0) return 1;
    dds_sleepfor(DDS_MSECS(10));
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 4 || (strcmp(argv[3], "ahead") != 0 && strcmp(argv[3], "answer") != 0)) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS ahead|answer\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double seconds = strtod(argv[2], NULL);
  const int answer = strcmp(argv[3], "answer") == 0;
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return 2;
  const dds_entity_t ctopic = dds_create_topic(participant, &hdrive_msg_CurrentCommand_desc, "hdrive/current_command", NULL, NULL);
  const dds_entity_t mtopic = dds_create_topic(participant, &hdrive_msg_MeasuredState_desc, "hdrive/measured_state", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));  /* matches readers of either kind */
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = dds_create_writer(participant, ctopic, qos, NULL);
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t reader = answer ? dds_create_reader(participant, mtopic, qos, NULL) : 0;
  dds_delete_qos(qos);
  if (ctopic < 0 || mtopic < 0 || writer < 0 || reader < 0) return 2;
  if (!wait_for_match(writer)) {
    fprintf(stderr, "intruder: no reader of hdrive/current_command on domain %u\n", (unsigned)domain);
    return 1;
  }
  dds_sleepfor(DDS_MSECS(300)); /* every reader matched on its side too */
  hdrive_msg_CurrentCommand c;
  memset(&c, 0, sizeof c);
  c.enable = true;
  c.i_x = c.i_y1 = c.i_y2 = 5.0;
  unsigned long long first_answered = 0, sent = 0;
  int seen = 0;
  const dds_time_t end = dds_time() + (dds_duration_t)(seconds * 1e9);
  while (dds_time() < end) {
    c.seq = 1000000000ull + sent;
    if (answer) {
      void* ptrs[8] = {NULL};
      dds_sample_info_t infos[8];
      const dds_return_t n = dds_take(reader, ptrs, infos, 8, 8);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const hdrive_msg_MeasuredState* m = ptrs[i];
        c.measured_seq = m->seq;
        c.t = m->t;
        if (!seen) first_answered = m->seq;
        seen = 1;
      }
      if (n > 0) dds_return_loan(reader, ptrs, n);
    } else {
      c.measured_seq = 1000000000ull + sent;
      c.t = 1e6;
    }
    if (!answer || seen) {
      if (dds_write(writer, &c) != DDS_RETCODE_OK) return 2;
      ++sent;
    }
    dds_sleepfor(DDS_USECS(500));
  }
  printf("sent=%llu answered_from=%llu\n", sent, first_answered);
  dds_sleepfor(DDS_MSECS(200)); /* reliable delivery before the participant goes */
  dds_delete(participant);
  return answer && !seen ? 1 : 0;
}
