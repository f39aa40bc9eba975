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
 * An optional fifth argument makes the plant and setpoint samples hostile in content too:
 *   nan, inf    every float field NaN, or +-infinity (alternating sign);
 *   back, repeat, jump   seq running backwards, repeating, or jumping by 1e6 per sample;
 *   future, past         t 1000 s ahead of the sniffed sample, or 1000 s behind;
 *   burst       the whole SECONDS one burst: samples back to back, no sleep between writes, in
 *               batches of kBurstBatch (Cyclone's WriteBatch, flushed after each batch; the sniffing
 *               reader is polled once per batch), at least 10x the loop rate
 *               RATE (the optional sixth argument, Hz, default 2000): the achieved rate is printed
 *               as burst_rate=R and the intruder exits 3 when it is below 10 x RATE (the burst
 *               was not delivered as asked; a slower "burst" would prove nothing).
 * (Out-of-range enum values cannot be sent from here: Cyclone refuses them when it serializes;
 * tests/services/injector.cpp --role enums sends them over Fast DDS.)
 * Prints "sent=N answered_from=SEQ" and exits 0 when it published, 1 when no reader matched
 * within 10 s (or, for answer, no sample arrived), 2 on bad usage or DDS errors, 3 for a burst
 * below 10x. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "hdrive.h"

/* A burst's writes between two polls of the sniffing reader (its newest sample changes once per
 * loop period; a take per write would halve the write rate). */
#define kBurstBatch 16
/* What "a burst at 10x the rate" means (issue 12): samples at >= 10 times the loop rate. */
#define kBurstFactor 10.0

enum content { PLAIN, NAN_ALL, INF_ALL, SEQ_BACK, SEQ_REPEAT, SEQ_JUMP, T_FUTURE, T_PAST, BURST };

static enum content content_of(const char* name) {
  static const char* names[] = {"plain", "nan", "inf", "back", "repeat", "jump", "future", "past", "burst"};
  for (int i = 0; i < (int)(sizeof names / sizeof names[0]); ++i)
    if (strcmp(name, names[i]) == 0) return (enum content)i;
  return (enum content)-1;
}

/* Every double of a sample, for the nan and inf contents. */
static void fill_doubles(double* const* fields, int n, enum content how, unsigned long long k) {
  const double v = how == NAN_ALL ? NAN : ((k % 2) ? -INFINITY : INFINITY);
  for (int i = 0; i < n; ++i) *fields[i] = v;
}

/* seq and t as the content asks, from the honest values. */
static void hostile_numbers(enum content how, uint64_t k, uint64_t* seq, double* t) {
  if (how == SEQ_BACK) *seq = *seq > k + 1 ? *seq - 2 * k - 1 : 0;
  if (how == SEQ_REPEAT) *seq = 1000000000ull;
  if (how == SEQ_JUMP) *seq += 1000000ull * k;
  if (how == T_FUTURE) *t += 1000.0;
  if (how == T_PAST) *t -= 1000.0;
}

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
  const char* mode = argc >= 4 ? argv[3] : "";
  const int answer = strcmp(mode, "answer") == 0, plant = strcmp(mode, "plant") == 0, setpoint = strcmp(mode, "setpoint") == 0;
  const enum content how = argc >= 5 ? content_of(argv[4]) : PLAIN;
  const double loop_rate = argc == 6 ? strtod(argv[5], NULL) : 2000.0;
  if (argc < 4 || argc > 6 || (argc == 6 && (how != BURST || !(loop_rate > 0.0))) || !(answer || plant || setpoint || strcmp(mode, "ahead") == 0) || (int)how < 0 ||
      (how != PLAIN && !(plant || setpoint))) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS ahead|answer|plant|setpoint [plain|nan|inf|back|repeat|jump|future|past|burst [RATE]]\n"
                    "       (contents other than plain: plant and setpoint only; RATE: the loop's, Hz, burst only)\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double seconds = strtod(argv[2], NULL);
  const int sniff = answer || plant || setpoint;
  if (how == BURST) {
    /* Batched writes (several samples per datagram, sent on dds_write_flush or a full packet):
     * one sendmsg per sample to every reader holds a loaded 2-core VM to 3-6 kHz. The user's
     * CYCLONEDDS_URI, if any, still applies (a later fragment wins). */
    const char* env = getenv("CYCLONEDDS_URI");
    char config[4096];
    snprintf(config, sizeof config, "%s%s<Internal><WriteBatch>true</WriteBatch></Internal>", env ? env : "",
             env && *env ? "," : "");
    if (dds_create_domain(domain, config) < 0) return 2;
  }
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
  unsigned long long first_answered = 0, sent = 0, burst_sent = 0;
  int seen = 0;
  dds_time_t burst_first = 0, burst_last = 0;
  const dds_time_t end = dds_time() + (dds_duration_t)(seconds * 1e9);
  while (dds_time() < end) {
    c.seq = 1000000000ull + sent;
    if (sniff && (how != BURST || !seen || sent % kBurstBatch == 0)) {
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
        if (how == NAN_ALL || how == INF_ALL) {
          double* const f[] = {&fake.t, &fake.x, &fake.y1, &fake.y2, &fake.theta, &fake.x_dot, &fake.y1_dot, &fake.y2_dot, &fake.theta_dot};
          fill_doubles(f, 9, how, sent);
        }
        hostile_numbers(how, sent, &fake.seq, &fake.t);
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
        if (how == NAN_ALL || how == INF_ALL) {
          double* const f[] = {&sp.t, &sp.x_pos, &sp.x_vel, &sp.x_acc, &sp.x_i_ff, &sp.y1_pos, &sp.y1_vel, &sp.y1_acc,
                               &sp.y1_i_ff, &sp.y2_pos, &sp.y2_vel, &sp.y2_acc, &sp.y2_i_ff};
          fill_doubles(f, 13, how, sent);
        }
        hostile_numbers(how, sent, &sp.seq, &sp.t);
        rc = dds_write(writer, &sp);
      } else {
        rc = dds_write(writer, &c);
      }
      if (rc != DDS_RETCODE_OK) return 2;
      ++sent;
      if (how == BURST) {
        if (sent % kBurstBatch == 0) dds_write_flush(writer);
        burst_last = dds_time();
        if (burst_sent++ == 0) burst_first = burst_last;
      }
    }
    if (how != BURST || !seen) dds_sleepfor(DDS_USECS(500)); /* the loop rate (2 kHz); a burst never sleeps */
  }
  if (how == BURST) dds_write_flush(writer);
  printf("sent=%llu answered_from=%llu\n", sent, first_answered);
  if (how == BURST) {
    /* samples per second from the first write to the last (sent - 1 intervals) */
    const double span = (double)(burst_last - burst_first) * 1e-9;
    const double achieved = burst_sent > 1 && span > 0.0 ? (double)(burst_sent - 1) / span : 0.0;
    printf("burst_rate=%.0f Hz over %.3f s (%llu samples; asked >= %.0f x %.0f Hz)\n", achieved, span, burst_sent,
           kBurstFactor, loop_rate);
    if (!(achieved >= kBurstFactor * loop_rate)) {
      fprintf(stderr, "intruder: burst at %.0f Hz, below %.0f x the loop rate %.0f Hz\n", achieved, kBurstFactor, loop_rate);
      dds_delete(participant);
      return 3;
    }
  }
  dds_sleepfor(DDS_MSECS(200)); /* reliable delivery before the participant goes */
  dds_delete(participant);
  return sniff && !seen ? 1 : 0;
}
