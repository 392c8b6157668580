/* --echo: a reader on every topic the console publishes, with the QoS
 * `ros2 topic echo` asks of reliable publishers (RELIABLE, VOLATILE,
 * KEEP_LAST 10) and rmw_cyclonedds's type names. It publishes nothing; it
 * takes and counts every sample on Cyclone's receive thread, so the
 * console's writers run the whole reliable protocol (heartbeats,
 * acknowledgements, repairs) towards a second DDS implementation.
 * bench/loop_lateness.py attaches it to measure what that costs the
 * console's real-time loop; --echo-best-effort (the same readers, no
 * reliable protocol) separates the cost of the sends from the protocol's. */
#include <stdatomic.h>
#include <string.h>
#include <time.h>

#include "peer_echo.h"
#include "peer_dds.h"

#include "geometry_msgs/msg/PoseStamped.h"
#include "lapsurgie_msgs/msg/BridgeRequest.h"
#include "lapsurgie_msgs/msg/ConsoleState.h"
#include "sensor_msgs/msg/JointState.h"

#define PEER_TYPE_REQUEST "lapsurgie_msgs::msg::dds_::BridgeRequest_"

enum { ECHO_DEPTH = 10, ECHO_TAKE = 16, ECHO_TOPICS = 8, ECHO_MATCH_MAX = 16 };
enum { ECHO_POSE, ECHO_JOINT, ECHO_STATE, ECHO_REQUEST };

typedef struct echo_topic {
  char name[PEER_TOPIC_MAX];
  const char *type_name;
  dds_entity_t reader;
  _Atomic uint64_t received; /* by the listener */
  uint32_t matched, max_matched;
  name_set writer_types;
} echo_topic;

static const struct {
  const char *suffix;
  int type;
} echo_specs[ECHO_TOPICS] = {
    {"/left/servo_cp", ECHO_POSE},          {"/right/servo_cp", ECHO_POSE},
    {"/left/jaw/servo_jp", ECHO_JOINT},     {"/right/jaw/servo_jp", ECHO_JOINT},
    {"/left/tool/setpoint_cp", ECHO_POSE},  {"/right/tool/setpoint_cp", ECHO_POSE},
    {"/console/state", ECHO_STATE},         {"/robot/request", ECHO_REQUEST}};

static void on_data(dds_entity_t reader, void *arg) {
  echo_topic *t = arg;
  void *samples[ECHO_TAKE];
  dds_sample_info_t infos[ECHO_TAKE];
  for (;;) {
    samples[0] = NULL; /* loaned */
    dds_return_t n = dds_take(reader, samples, infos, ECHO_TAKE, ECHO_TAKE);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; i++)
      if (infos[i].valid_data) atomic_fetch_add(&t->received, 1);
    dds_return_loan(reader, samples, n);
  }
}

static int open_readers(peer_dds *dds, const peer_options *opt, echo_topic topics[ECHO_TOPICS]) {
  const dds_topic_descriptor_t *desc[4] = {
      peer_ros2_descriptor(&geometry_msgs_msg_PoseStamped_desc, PEER_TYPE_POSE),
      peer_ros2_descriptor(&sensor_msgs_msg_JointState_desc, PEER_TYPE_JOINT),
      peer_ros2_descriptor(&lapsurgie_msgs_msg_ConsoleState_desc, PEER_TYPE_STATE),
      peer_ros2_descriptor(&lapsurgie_msgs_msg_BridgeRequest_desc, PEER_TYPE_REQUEST)};
  static const char *const type_names[4] = {PEER_TYPE_POSE, PEER_TYPE_JOINT, PEER_TYPE_STATE,
                                            PEER_TYPE_REQUEST};
  for (int k = 0; k < 4; k++)
    if (desc[k] == NULL) {
      snprintf(dds->error, sizeof dds->error, "descriptors: out of slots");
      return -1;
    }
  if (peer_dds_participant(dds, opt) != 0) return -1;
  dds_qos_t *q = dds_create_qos();
  if (opt->echo_best_effort)
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  else
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, ECHO_DEPTH);
  peer_qos_xcdr1(q);
  int rc = 0;
  for (int i = 0; i < ECHO_TOPICS && rc == 0; i++) {
    echo_topic *t = &topics[i];
    snprintf(t->name, PEER_TOPIC_MAX, "rt%s%s", opt->prefix, echo_specs[i].suffix);
    t->type_name = type_names[echo_specs[i].type];
    dds_entity_t topic = dds_create_topic(dds->participant, desc[echo_specs[i].type], t->name, NULL, NULL);
    dds_listener_t *l = dds_create_listener(t);
    dds_lset_data_available(l, on_data);
    t->reader = topic < 0 ? topic : dds_create_reader(dds->participant, topic, q, l);
    dds_delete_listener(l);
    if (t->reader < 0) {
      snprintf(dds->error, sizeof dds->error, "%.160s: %.80s", t->name, dds_strretcode(t->reader));
      rc = -1;
    }
  }
  dds_delete_qos(q);
  return rc;
}

static void poll_matches(echo_topic topics[ECHO_TOPICS]) {
  dds_instance_handle_t ih[ECHO_MATCH_MAX];
  for (int i = 0; i < ECHO_TOPICS; i++) {
    echo_topic *t = &topics[i];
    dds_return_t n = dds_get_matched_publications(t->reader, ih, ECHO_MATCH_MAX);
    t->matched = n < 0 ? 0 : (uint32_t)n;
    if (t->matched > t->max_matched) t->max_matched = t->matched;
    for (dds_return_t k = 0; k < n && k < ECHO_MATCH_MAX; k++) {
      dds_builtintopic_endpoint_t *e = dds_get_matched_publication_data(t->reader, ih[k]);
      if (e == NULL) continue;
      name_set_add(&t->writer_types, e->type_name);
      dds_builtintopic_free_endpoint(e);
    }
  }
}

static int write_report(const char *path, const peer_options *opt, const char *version_line,
                        double ran_s, echo_topic topics[ECHO_TOPICS]) {
  FILE *f = fopen(path, "w");
  if (f == NULL) return -1;
  /* Topic and type names are the peer's own: plain ASCII, nothing to escape. */
  fprintf(f, "{\n  \"peer\": \"%s\",\n  \"mode\": \"echo\",\n", version_line);
  fprintf(f, "  \"options\": {\"domain\": %u, \"prefix\": \"%s\", \"loopback\": %s},\n", opt->domain,
          opt->prefix, opt->loopback ? "true" : "false");
  fprintf(f, "  \"qos\": {\"reliability\": \"%s\", \"durability\": \"volatile\", \"history\": "
             "\"keep_last\", \"depth\": %d},\n",
          opt->echo_best_effort ? "best_effort" : "reliable", ECHO_DEPTH);
  fprintf(f, "  \"ran_s\": %.3f,\n  \"topics\": [", ran_s);
  for (int i = 0; i < ECHO_TOPICS; i++) {
    const echo_topic *t = &topics[i];
    fprintf(f, "%s\n    {\"topic\": \"%s\", \"type_name\": \"%s\", \"received\": %llu, ", i ? "," : "",
            t->name, t->type_name, (unsigned long long)atomic_load(&t->received));
    fprintf(f, "\"matched_writers\": %u, \"max_matched_writers\": %u, \"writer_type_names\": [",
            t->matched, t->max_matched);
    for (size_t k = 0; k < t->writer_types.n; k++)
      fprintf(f, "%s\"%s\"", k ? ", " : "", t->writer_types.v[k]);
    fputs("]}", f);
  }
  fputs("\n  ]\n}\n", f);
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}

int peer_echo_run(const peer_options *opt, const char *version_line, volatile sig_atomic_t *stop) {
  static echo_topic topics[ECHO_TOPICS]; /* the listeners' arguments: outlive the readers */
  memset(topics, 0, sizeof topics);
  peer_dds dds;
  memset(&dds, 0, sizeof dds);
  int rc = open_readers(&dds, opt, topics);
  const double start = peer_now_monotonic();
  double ran_s = 0.0;
  bool all_matched = false;
  while (rc == 0 && !*stop && (opt->run_for < 0 || ran_s < opt->run_for)) {
    const struct timespec tick = {0, 100 * 1000 * 1000};
    nanosleep(&tick, NULL);
    poll_matches(topics);
    ran_s = peer_now_monotonic() - start;
    bool now_all = true;
    for (int i = 0; i < ECHO_TOPICS; i++) now_all = now_all && topics[i].matched > 0;
    if (opt->verbose && now_all != all_matched)
      fprintf(stderr, "echo: %s every console topic at %.1f s\n", now_all ? "matched" : "lost", ran_s);
    all_matched = now_all;
  }
  if (rc != 0) fprintf(stderr, "lapsurgie-cyclone-peer: DDS error: %s\n", dds.error);
  /* Deleting the participant deletes the readers and waits for their listeners. */
  if (dds.participant > 0) dds_delete(dds.participant);
  if (dds.domain > 0) dds_delete(dds.domain);
  if (rc == 0 && opt->report != NULL && write_report(opt->report, opt, version_line, ran_s, topics) != 0) {
    fprintf(stderr, "lapsurgie-cyclone-peer: cannot write %s\n", opt->report);
    rc = -1;
  }
  for (int i = 0; i < ECHO_TOPICS; i++) name_set_clear(&topics[i].writer_types);
  return rc == 0 ? 0 : 1;
}
