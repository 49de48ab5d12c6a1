/* A ROS 2 machine on Cyclone DDS, as seen by harc: Eclipse Cyclone DDS 0.10 (Debian's
 * libddsc), with the ROS 2 wire layouts of ros2_types.idl and harc's own system.idl, both
 * compiled by Cyclone's idlc. It shares no code with harc.
 *   cyclone_peer listen DOMAIN TOPIC string|joint_state|health SECONDS
 *       prints "received N", then the first sample ("first: ...") and, for joint_state,
 *       "rate: R Hz" over the samples received
 *   cyclone_peer talk DOMAIN TOPIC SECONDS RATE_HZ     writes std_msgs/String "cyclone <n>"
 *   cyclone_peer discover DOMAIN SECONDS -
 *       prints "writer TOPIC TYPE" and "reader TOPIC TYPE" for every remote endpoint that
 *       Cyclone accepted in discovery (its built-in DCPSPublication/DCPSSubscription)
 *   cyclone_peer call DOMAIN SERVICE CALLS TIMEOUT_S   std_srvs/Trigger as rmw_cyclonedds
 *       calls it (rq/<service>Request, rr/<service>Reply, the request header in the
 *       payload); prints one "reply <seq> success=<0|1> message=<text>" line per reply
 *       that matches the header it sent, then "replies N of CALLS". */
#include <dds/dds.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ros2_types.h"

/* cyclone_health.c: the harc_msgs/Health reader, kept apart because system.h (from harc's
 * IDL) defines the same standard types as ros2_types.h. */
int listen_health(dds_entity_t participant, const char* topic, int seconds, char* first,
                  size_t first_size);

static dds_qos_t* reader_qos(void) {
  /* Best effort, volatile, deep: matches harc's sensor (best-effort) and reliable writers. */
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1000);
  return q;
}

static dds_qos_t* reliable_qos(int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

static int64_t now_ns(void) { return dds_time(); }

static int listen(dds_entity_t p, const char* topic_name, const char* kind, int seconds) {
  char first[512] = "";
  int received = 0;
  if (strcmp(kind, "health") == 0) {
    received = listen_health(p, topic_name, seconds, first, sizeof first);
    printf("received %d\nfirst: %s\n", received, first);
    return 0;
  }
  const int strings = strcmp(kind, "string") == 0;
  if (!strings && strcmp(kind, "joint_state") != 0) {
    fprintf(stderr, "unknown kind %s\n", kind);
    return 2;
  }
  const dds_topic_descriptor_t* desc =
      strings ? &std_msgs_msg_dds__String__desc : &sensor_msgs_msg_dds__JointState__desc;
  dds_entity_t t = dds_create_topic(p, desc, topic_name, NULL, NULL);
  dds_qos_t* q = reader_qos();
  dds_entity_t r = dds_create_reader(p, t, q, NULL);
  dds_delete_qos(q);
  if (r < 0) {
    fprintf(stderr, "reader: %s\n", dds_strretcode(-r));
    return 1;
  }
  const int64_t end = now_ns() + DDS_SECS(seconds);
  int64_t first_ns = 0, last_ns = 0;
  while (now_ns() < end) {
    void* samples[64] = {0};
    dds_sample_info_t infos[64];
    const int n = dds_take(r, samples, infos, 64, 64);
    for (int k = 0; k < n; k++) {
      if (!infos[k].valid_data) continue;
      if (received == 0) first_ns = now_ns();
      last_ns = now_ns();
      if (received++ > 0) continue;
      if (strings) {
        snprintf(first, sizeof first, "%s", ((std_msgs_msg_dds__String_*)samples[k])->data);
      } else {
        const sensor_msgs_msg_dds__JointState_* js = samples[k];
        snprintf(first, sizeof first, "%" PRIu32 " joints, %s = %.4f", js->name._length,
                 js->name._length ? js->name._buffer[0] : "?",
                 js->position._length ? js->position._buffer[0] : 0.0);
      }
    }
    if (n > 0) dds_return_loan(r, samples, n);
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("received %d\nfirst: %s\n", received, first);
  if (!strings && received > 1)
    printf("rate: %.1f Hz\n", (received - 1) / ((double)(last_ns - first_ns) * 1e-9));
  return 0;
}

static int talk(dds_entity_t p, const char* topic_name, int seconds, int rate_hz) {
  dds_entity_t t = dds_create_topic(p, &std_msgs_msg_dds__String__desc, topic_name, NULL, NULL);
  dds_qos_t* q = reliable_qos(10);
  dds_entity_t w = dds_create_writer(p, t, q, NULL);
  dds_delete_qos(q);
  if (w < 0) {
    fprintf(stderr, "writer: %s\n", dds_strretcode(-w));
    return 1;
  }
  char text[64];
  int sent = 0;
  for (int i = 0; i < seconds * rate_hz; i++) {
    std_msgs_msg_dds__String_ m;
    snprintf(text, sizeof text, "cyclone %d", sent++);
    m.data = text;
    dds_write(w, &m);
    dds_sleepfor(DDS_SECS(1) / rate_hz);
  }
  dds_publication_matched_status_t pm;
  dds_get_publication_matched_status(w, &pm);
  printf("sent %d matched %" PRIu32 "\n", sent, pm.current_count);
  return 0;
}

static int call(dds_entity_t p, const char* service, int calls, int timeout_s) {
  char request_topic[256], reply_topic[256];
  snprintf(request_topic, sizeof request_topic, "rq/%sRequest", service);
  snprintf(reply_topic, sizeof reply_topic, "rr/%sReply", service);
  dds_entity_t tq = dds_create_topic(p, &std_srvs_srv_dds__Trigger_Request__desc, request_topic,
                                     NULL, NULL);
  dds_entity_t tr = dds_create_topic(p, &std_srvs_srv_dds__Trigger_Response__desc, reply_topic,
                                     NULL, NULL);
  dds_qos_t* q = reliable_qos(10);
  dds_entity_t w = dds_create_writer(p, tq, q, NULL);
  dds_entity_t r = dds_create_reader(p, tr, q, NULL);
  dds_delete_qos(q);
  if (w < 0 || r < 0) {
    fprintf(stderr, "service endpoints: %s\n", dds_strretcode(-(w < 0 ? w : r)));
    return 1;
  }
  /* rmw_cyclonedds: the client id is its request writer's instance handle. */
  dds_instance_handle_t client = 0;
  dds_get_instance_handle(w, &client);
  /* Wait for the service (both directions matched), as rmw's service_is_available does. */
  const int64_t ready_by = now_ns() + DDS_SECS(timeout_s);
  for (;;) {
    dds_publication_matched_status_t pm;
    dds_subscription_matched_status_t sm;
    dds_get_publication_matched_status(w, &pm);
    dds_get_subscription_matched_status(r, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    if (now_ns() > ready_by) {
      printf("service %s not available\nreplies 0 of %d\n", service, calls);
      return 0;
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  int replies = 0;
  for (int i = 1; i <= calls; i++) {
    std_srvs_srv_dds__Trigger_Request_ req = {client, i, 0};
    dds_write(w, &req);
    const int64_t deadline = now_ns() + DDS_SECS(timeout_s);
    int got = 0;
    while (!got && now_ns() < deadline) {
      void* samples[8] = {0};
      dds_sample_info_t infos[8];
      const int n = dds_take(r, samples, infos, 8, 8);
      for (int k = 0; k < n; k++) {
        const std_srvs_srv_dds__Trigger_Response_* rep = samples[k];
        if (!infos[k].valid_data) continue;
        /* rmw_take_response drops replies for other clients and other requests. */
        if (rep->rmw_client_guid != client || rep->rmw_sequence_number != i) continue;
        printf("reply %d success=%d message=%s\n", i, rep->success ? 1 : 0, rep->message);
        got = 1;
      }
      if (n > 0) dds_return_loan(r, samples, n);
      if (!got) dds_sleepfor(DDS_MSECS(5));
    }
    replies += got;
  }
  printf("replies %d of %d\n", replies, calls);
  return 0;
}

static void print_endpoints(dds_entity_t reader, const char* what, dds_instance_handle_t self) {
  /* Taken in batches until none is left: a whole stack has more endpoints than one batch. */
  for (;;) {
    void* samples[64] = {0};
    dds_sample_info_t infos[64];
    const int n = dds_take(reader, samples, infos, 64, 64);
    if (n <= 0) break;
    for (int k = 0; k < n; k++) {
      const dds_builtintopic_endpoint_t* e = samples[k];
      if (!infos[k].valid_data || e->participant_instance_handle == self) continue;
      printf("%s %s %s\n", what, e->topic_name, e->type_name);
    }
    dds_return_loan(reader, samples, n);
  }
}

static int discover(dds_entity_t p, int seconds) {
  dds_entity_t w = dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  dds_entity_t r = dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  if (w < 0 || r < 0) return 1;
  dds_instance_handle_t self = 0;
  dds_get_instance_handle(p, &self);
  dds_sleepfor(DDS_SECS(seconds));
  print_endpoints(w, "writer", self);
  print_endpoints(r, "reader", self);
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 5 && strcmp(argv[1], "discover") == 0) {
    dds_entity_t p = dds_create_participant(atoi(argv[2]), NULL, NULL);
    const int rc = p < 0 ? 1 : discover(p, atoi(argv[3]));
    fflush(stdout);
    dds_delete(p);
    return rc;
  }
  if (argc < 6) {
    fprintf(stderr, "usage: see the comment at the top of cyclone_peer.c\n");
    return 2;
  }
  const char* mode = argv[1];
  dds_entity_t p = dds_create_participant(atoi(argv[2]), NULL, NULL);
  if (p < 0) {
    fprintf(stderr, "participant: %s\n", dds_strretcode(-p));
    return 1;
  }
  int rc = 2;
  if (strcmp(mode, "listen") == 0) rc = listen(p, argv[3], argv[4], atoi(argv[5]));
  if (strcmp(mode, "talk") == 0) rc = talk(p, argv[3], atoi(argv[4]), atoi(argv[5]));
  if (strcmp(mode, "call") == 0) rc = call(p, argv[3], atoi(argv[4]), atoi(argv[5]));
  fflush(stdout);
  dds_delete(p);
  return rc;
}
