/* A foreign writer of live-parameter requests, in plain C: Cyclone DDS 0.10 dds_* calls and the
 * idlc-generated types of idl/hdrive.idl only (no hdrive code).
 *
 *   hdrive-interop-cyclone-param-intruder DOMAIN
 *
 * Sends every hostile set it knows to the servo and the supervisor on hdrive/parameter_request
 * (NaN, +-infinity, a fraction for an integer, out of bounds, an unknown name, a name twice, nine
 * names, a sample 1e18 ahead, a sample already served), then a burst of 200 NaN sets back to back,
 * and collects hdrive/parameter_answer for 3 s. A request's final answer is the one with in_force
 * set (a validated set is first answered with in_force false, then with the values in force or
 * the refusal). Prints one line per request ("id service rule") and a summary
 * "requests=N final=N accepted=N", and exits 0 when every request has a final answer and none was
 * accepted, 3 when one was accepted, 4 when one is unanswered, 1 when no service's reader matched
 * within 10 s, 2 on DDS errors. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "hdrive.h"

enum { kBurst = 200, kMaxRequests = 64 + kBurst };

struct hostile {
  const char* service;
  const char* names;
  double value;
  uint64_t at_sample;
};

static const struct hostile kSets[] = {
    {"servo", "current_limit", NAN, 0},
    {"servo", "current_limit", INFINITY, 0},
    {"servo", "crossover_hz", -INFINITY, 0},
    {"servo", "setpoint_timeout", 2.5, 0},
    {"servo", "current_limit", 1e300, 0},
    {"servo", "gain", 1.0, 0},
    {"servo", "current_limit,current_limit", 3.0, 0},
    {"servo", "current_limit,current_limit,current_limit,current_limit,current_limit,current_limit,current_limit,"
              "current_limit,current_limit", 3.0, 0},
    {"servo", "current_limit", 3.0, 1000000000000000000ull},
    {"servo", "current_limit", 3.0, 1},
    {"supervisor", "k0", NAN, 0},
    {"supervisor", "k1", INFINITY, 0},
    {"supervisor", "k0", 0.0, 0},
    {"supervisor", "travel_limit", 5.0, 0},
    {"supervisor", "k0", 80.0, 1000000000000000000ull},
};

static struct {
  uint64_t id;
  const char* service;
  int final, accepted;
  char rule[32];
} requests[kMaxRequests];
static int nrequests = 0;

static int send_set(dds_entity_t writer, const struct hostile* h) {
  hdrive_msg_ParameterRequest r;
  memset(&r, 0, sizeof r);
  r.request_id = 7000000 + (uint64_t)nrequests;
  r.client_id = 4242;
  snprintf(r.client, sizeof r.client, "param intruder");
  snprintf(r.service, sizeof r.service, "%s", h->service);
  r.op = hdrive_msg_PARAMETER_SET;
  r.at_sample = h->at_sample;
  snprintf(r.names, sizeof r.names, "%s", h->names);
  r.value0 = r.value1 = r.value2 = r.value3 = r.value4 = r.value5 = r.value6 = r.value7 = h->value;
  requests[nrequests].id = r.request_id;
  requests[nrequests].service = h->service;
  ++nrequests;
  return dds_write(writer, &r) == DDS_RETCODE_OK;
}

static void take_answers(dds_entity_t reader) {
  void* ptrs[32] = {NULL};
  dds_sample_info_t infos[32];
  dds_return_t n;
  while ((n = dds_take(reader, ptrs, infos, 32, 32)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      const hdrive_msg_ParameterAnswer* a = ptrs[i];
      if (!infos[i].valid_data || !a->in_force) continue;
      for (int k = 0; k < nrequests; ++k) {
        if (requests[k].id != a->request_id || requests[k].final) continue;
        requests[k].final = 1;
        requests[k].accepted = a->accepted;
        snprintf(requests[k].rule, sizeof requests[k].rule, "%s", a->rule);
      }
    }
    dds_return_loan(reader, ptrs, n);
  }
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s DOMAIN\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return 2;
  const dds_entity_t rtopic =
      dds_create_topic(participant, &hdrive_msg_ParameterRequest_desc, "hdrive/parameter_request", NULL, NULL);
  const dds_entity_t atopic =
      dds_create_topic(participant, &hdrive_msg_ParameterAnswer_desc, "hdrive/parameter_answer", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();  /* hdrive's command profile: reliable, keep all, volatile */
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = dds_create_writer(participant, rtopic, qos, NULL);
  const dds_entity_t reader = dds_create_reader(participant, atopic, qos, NULL);
  dds_delete_qos(qos);
  if (rtopic < 0 || atopic < 0 || writer < 0 || reader < 0) return 2;
  /* Both parameter services (servo, supervisor) read the topic; the logger may read it too. */
  dds_publication_matched_status_t st;
  const dds_time_t deadline = dds_time() + DDS_SECS(10);
  while (dds_get_publication_matched_status(writer, &st) != DDS_RETCODE_OK || st.current_count < 2) {
    if (dds_time() > deadline) {
      fprintf(stderr, "param intruder: fewer than two readers of hdrive/parameter_request on domain %u\n", (unsigned)domain);
      return 1;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_sleepfor(DDS_MSECS(300)); /* the answer readers matched on the services' side too */
  for (size_t i = 0; i < sizeof kSets / sizeof kSets[0]; ++i) {
    if (!send_set(writer, &kSets[i])) return 2;
    dds_sleepfor(DDS_MSECS(20));
    take_answers(reader);
  }
  for (int i = 0; i < kBurst; ++i) {
    if (!send_set(writer, &kSets[i % 2 ? 0 : 10])) return 2;
  }
  const dds_time_t end = dds_time() + DDS_SECS(3);
  int unanswered = 1;
  while (unanswered && dds_time() < end) {
    dds_sleepfor(DDS_MSECS(20));
    take_answers(reader);
    unanswered = 0;
    for (int k = 0; k < nrequests; ++k) unanswered += !requests[k].final;
  }
  int final = 0, accepted = 0;
  for (int k = 0; k < nrequests; ++k) {
    final += requests[k].final;
    accepted += requests[k].accepted;
    if (k < (int)(sizeof kSets / sizeof kSets[0]))
      printf("%llu %s %s\n", (unsigned long long)requests[k].id, requests[k].service,
             requests[k].final ? requests[k].rule : "unanswered");
  }
  printf("requests=%d final=%d accepted=%d\n", nrequests, final, accepted);
  dds_delete(participant);
  return accepted ? 3 : final < nrequests ? 4 : 0;
}
