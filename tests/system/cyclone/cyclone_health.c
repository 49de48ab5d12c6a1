/* harc_msgs/Health through the C code idlc generated from harc's own idl/system.idl. */
#include <dds/dds.h>
#include <stdio.h>

#include "system.h"

int listen_health(dds_entity_t participant, const char* topic, int seconds, char* first,
                  size_t first_size) {
  dds_entity_t t =
      dds_create_topic(participant, &harc_msgs_msg_dds__Health__desc, topic, NULL, NULL);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 100);
  dds_entity_t r = dds_create_reader(participant, t, q, NULL);
  dds_delete_qos(q);
  if (r < 0) return -1;
  int received = 0;
  const dds_time_t end = dds_time() + DDS_SECS(seconds);
  while (dds_time() < end) {
    void* samples[16] = {0};
    dds_sample_info_t infos[16];
    const int n = dds_take(r, samples, infos, 16, 16);
    for (int k = 0; k < n; k++) {
      if (!infos[k].valid_data) continue;
      const harc_msgs_msg_dds__Health_* h = samples[k];
      if (received++ == 0)
        snprintf(first, first_size, "node=%s component_type=%s pid=%d state=%u", h->node,
                 h->component_type, (int)h->pid, (unsigned)h->state);
    }
    if (n > 0) dds_return_loan(r, samples, n);
    dds_sleepfor(DDS_MSECS(10));
  }
  return received;
}
