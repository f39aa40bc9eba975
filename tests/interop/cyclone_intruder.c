/* An intruder on the lab network, in plain C: Cyclone DDS 0.10 dds_* calls and the
 * idlc-generated types of idl/hdrive.idl only (no hdrive code). It publishes at 2 kHz for
 * SECONDS seconds after its writer first matched a reader:
 *
 *   hdrive-interop-cyclone-intruder DOMAIN SECONDS ahead|answer|plant|setpoint
 *   ahead:    hdrive/current_command as issue 12 describes the attack: enable = 1, 5 A on every
 *             motor, seq and measured_seq far ahead of the servo's (1e9 + n);
 *   answer:   the same commands answering the newest hdrive/measured_state sample it sniffed
 *             (measured_seq and t of that sample, seq far ahead);
 *   plant:    a second plant source: hdrive/measured_state claiming source = sim, numbered as the
 *             next sample of the real one (newest seq + 1), X 0.05 m off, t = 1e6 + n as a marker;
 *   setpoint: a second supervisor: hdrive/servo_setpoint for the next sample, enable and valid,
 *             every position 0.05 m off the measured one, 5 A feed-forward, seq far ahead.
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
  const char* mode = argc == 4 ? argv[3] : "";
  const int answer = strcmp(mode, "answer") == 0, plant = strcmp(mode, "plant") == 0, setpoint = strcmp(mode, "setpoint") == 0;
  if (argc != 4 || !(answer || plant || setpoint || strcmp(mode, "ahead") == 0)) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS ahead|answer|plant|setpoint\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double seconds = strtod(argv[2], NULL);
  const int sniff = answer || plant || setpoint;
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return 2;
  const dds_entity_t ctopic =
      plant      ? dds_create_topic(participant, &hdrive_msg_MeasuredState_desc, "hdrive/measured_state", NULL, NULL)
      : setpoint ? dds_create_topic(participant, &hdrive_msg_ServoSetpoint_desc, "hdrive/servo_setpoint", NULL, NULL)
                 : dds_create_topic(participant, &hdrive_msg_CurrentCommand_desc, "hdrive/current_command", NULL, NULL);
  const dds_entity_t mtopic =
      plant ? ctopic : dds_create_topic(participant, &hdrive_msg_MeasuredState_desc, "hdrive/measured_state", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));  /* matches readers of either kind */
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = dds_create_writer(participant, ctopic, qos, NULL);
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t reader = sniff ? dds_create_reader(participant, mtopic, qos, NULL) : 0;
  dds_delete_qos(qos);
  if (ctopic < 0 || mtopic < 0 || writer < 0 || reader < 0) return 2;
  if (!wait_for_match(writer)) {
    fprintf(stderr, "intruder: no reader of the topic on domain %u\n", (unsigned)domain);
    return 1;
  }
  dds_sleepfor(DDS_MSECS(300)); /* every reader matched on its side too */
  hdrive_msg_CurrentCommand c;
  memset(&c, 0, sizeof c);
  c.enable = true;
  c.i_x = c.i_y1 = c.i_y2 = 5.0;
  hdrive_msg_MeasuredState newest, fake;
  hdrive_msg_ServoSetpoint sp;
  memset(&newest, 0, sizeof newest);
  memset(&sp, 0, sizeof sp);
  unsigned long long first_answered = 0, sent = 0;
  int seen = 0;
  const dds_time_t end = dds_time() + (dds_duration_t)(seconds * 1e9);
  while (dds_time() < end) {
    c.seq = 1000000000ull + sent;
    if (sniff) {
      void* ptrs[8] = {NULL};
      dds_sample_info_t infos[8];
      const dds_return_t n = dds_take(reader, ptrs, infos, 8, 8);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const hdrive_msg_MeasuredState* m = ptrs[i];
        if (m->t >= 1e5) continue; /* our own fakes (plant mode reads the topic it writes) */
        newest = *m;
        if (!seen) first_answered = m->seq;
        seen = 1;
      }
      if (n > 0) dds_return_loan(reader, ptrs, n);
      c.measured_seq = newest.seq;
      c.t = newest.t;
    } else {
      c.measured_seq = 1000000000ull + sent;
      c.t = 1e6;
    }
    if (!sniff || seen) {
      dds_return_t rc;
      if (plant) {
        fake = newest;
        fake.seq = newest.seq + 1;
        fake.t = 1e6 + (double)sent;
        fake.x += 0.05;
        rc = dds_write(writer, &fake);
      } else if (setpoint) {
        sp.seq = 1000000000ull + sent;
        sp.measured_seq = newest.seq + 1;
        sp.t = newest.t;
        sp.enable = true;
        sp.valid = true;
        sp.x_pos = newest.x + 0.05;
        sp.y1_pos = newest.y1 + 0.05;
        sp.y2_pos = newest.y2 + 0.05;
        sp.x_i_ff = sp.y1_i_ff = sp.y2_i_ff = 5.0;
        rc = dds_write(writer, &sp);
      } else {
        rc = dds_write(writer, &c);
      }
      if (rc != DDS_RETCODE_OK) return 2;
      ++sent;
    }
    dds_sleepfor(DDS_USECS(500));
  }
  printf("sent=%llu answered_from=%llu\n", sent, first_answered);
  dds_sleepfor(DDS_MSECS(200)); /* reliable delivery before the participant goes */
  dds_delete(participant);
  return sniff && !seen ? 1 : 0;
}
