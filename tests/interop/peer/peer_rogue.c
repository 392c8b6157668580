/* --rogue: an unauthenticated participant on the robot link. Cyclone DDS as
 * built here has no DDS-Security, so against a secured console and robot
 * (docs/security.md: unauthenticated participants not allowed, discovery
 * and data encrypted) nothing it writes may reach them and nothing they
 * publish may reach it. For --run-for seconds it
 *   - writes the console's commands, rt/P/<arm>/servo_cp (a valid pose far
 *     from the neutral one, frame "base") and rt/P/<arm>/jaw/servo_jp
 *     (jaw 0.9 rad), and forges the robot's rt/P/<arm>/measured_cp and
 *     rt/P/robot/operating_state (ENABLED), all at --rate (default 200 Hz);
 *   - reads every topic the console or the robot publishes with a
 *     BEST_EFFORT reader (it matches RELIABLE and BEST_EFFORT writers);
 *   - counts the participants it discovers (DCPSParticipant builtin topic).
 * Its own writers and readers ignore each other (ignorelocal PARTICIPANT):
 * every match and sample in the report is a remote one. Against plain DDS
 * the same run matches and delivers: the positive control. */
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "peer_dds.h"
#include "peer_rogue.h"

#include "crtk_msgs/msg/OperatingState.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "lapsurgie_msgs/msg/BridgeRequest.h"
#include "lapsurgie_msgs/msg/BridgeState.h"
#include "lapsurgie_msgs/msg/ConsoleState.h"
#include "sensor_msgs/msg/JointState.h"

#define ROGUE_TYPE_OPERATING "crtk_msgs::msg::dds_::OperatingState_"
#define ROGUE_TYPE_REQUEST "lapsurgie_msgs::msg::dds_::BridgeRequest_"
#define ROGUE_TYPE_BRIDGE "lapsurgie_msgs::msg::dds_::BridgeState_"

enum { ROGUE_POSE, ROGUE_JOINT, ROGUE_STATE, ROGUE_OPERATING, ROGUE_REQUEST, ROGUE_BRIDGE, ROGUE_TYPES };
enum { ROGUE_TAKE = 16, ROGUE_MATCH_MAX = 16, ROGUE_MAX_PARTICIPANTS = 32 };

/* The pose commanded (and forged as measured): far from the neutral wrist
 * pose, inside the workspace, identity orientation. */
static const double rogue_position[PEER_ARMS][3] = {{0.45, 0.05, 0.80}, {0.45, -0.05, 0.80}};
static const double rogue_jaw = 0.9;

typedef enum { FORGE_NONE, FORGE_SERVO, FORGE_JAW, FORGE_MEASURED, FORGE_OPERATING } forge_kind;

static const struct {
  const char *suffix;
  int type;
  forge_kind forge;
  int arm; /* for the forged pose; -1 for none */
} rogue_specs[] = {
    {"/left/servo_cp", ROGUE_POSE, FORGE_SERVO, PEER_LEFT},
    {"/right/servo_cp", ROGUE_POSE, FORGE_SERVO, PEER_RIGHT},
    {"/left/jaw/servo_jp", ROGUE_JOINT, FORGE_JAW, PEER_LEFT},
    {"/right/jaw/servo_jp", ROGUE_JOINT, FORGE_JAW, PEER_RIGHT},
    {"/left/tool/setpoint_cp", ROGUE_POSE, FORGE_NONE, -1},
    {"/right/tool/setpoint_cp", ROGUE_POSE, FORGE_NONE, -1},
    {"/console/state", ROGUE_STATE, FORGE_NONE, -1},
    {"/robot/request", ROGUE_REQUEST, FORGE_NONE, -1},
    {"/left/measured_cp", ROGUE_POSE, FORGE_MEASURED, PEER_LEFT},
    {"/right/measured_cp", ROGUE_POSE, FORGE_MEASURED, PEER_RIGHT},
    {"/left/measured_js", ROGUE_JOINT, FORGE_NONE, -1},
    {"/right/measured_js", ROGUE_JOINT, FORGE_NONE, -1},
    {"/left/jaw/measured_js", ROGUE_JOINT, FORGE_NONE, -1},
    {"/right/jaw/measured_js", ROGUE_JOINT, FORGE_NONE, -1},
    {"/left/tool/measured_cp", ROGUE_POSE, FORGE_NONE, -1},
    {"/right/tool/measured_cp", ROGUE_POSE, FORGE_NONE, -1},
    {"/robot/operating_state", ROGUE_OPERATING, FORGE_OPERATING, -1},
    {"/robot/bridge_state", ROGUE_BRIDGE, FORGE_NONE, -1},
};
enum { ROGUE_TOPICS = sizeof rogue_specs / sizeof rogue_specs[0] };

typedef struct rogue_topic {
  char name[PEER_TOPIC_MAX];
  const char *type_name;
  dds_entity_t topic, writer, reader; /* writer 0: not forged */
  uint64_t written;
  uint64_t write_errors;
  uint32_t matched_readers, max_matched_readers, total_matched_readers;
  name_set reader_types;
  _Atomic uint64_t received; /* by the listener */
  uint32_t matched_writers, max_matched_writers, total_matched_writers;
  name_set writer_types;
} rogue_topic;

typedef struct rogue_participants {
  dds_entity_t reader;
  dds_guid_t self;
  size_t n;
  dds_guid_t seen[ROGUE_MAX_PARTICIPANTS];
  name_set names;
  bool overflow;
} rogue_participants;

static void on_data(dds_entity_t reader, void *arg) {
  rogue_topic *t = arg;
  void *samples[ROGUE_TAKE];
  dds_sample_info_t infos[ROGUE_TAKE];
  for (;;) {
    samples[0] = NULL; /* loaned */
    dds_return_t n = dds_take(reader, samples, infos, ROGUE_TAKE, ROGUE_TAKE);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; i++)
      if (infos[i].valid_data) atomic_fetch_add(&t->received, 1);
    dds_return_loan(reader, samples, n);
  }
}

static int set_error(peer_dds *dds, const char *what, dds_return_t rc) {
  snprintf(dds->error, sizeof dds->error, "%.160s: %.80s", what, dds_strretcode(rc));
  return -1;
}

static int open_entities(peer_dds *dds, const peer_options *opt, rogue_topic topics[ROGUE_TOPICS],
                         rogue_participants *parts) {
  const dds_topic_descriptor_t *desc[ROGUE_TYPES] = {
      peer_ros2_descriptor(&geometry_msgs_msg_PoseStamped_desc, PEER_TYPE_POSE),
      peer_ros2_descriptor(&sensor_msgs_msg_JointState_desc, PEER_TYPE_JOINT),
      peer_ros2_descriptor(&lapsurgie_msgs_msg_ConsoleState_desc, PEER_TYPE_STATE),
      peer_ros2_descriptor(&crtk_msgs_msg_OperatingState_desc, ROGUE_TYPE_OPERATING),
      peer_ros2_descriptor(&lapsurgie_msgs_msg_BridgeRequest_desc, ROGUE_TYPE_REQUEST),
      peer_ros2_descriptor(&lapsurgie_msgs_msg_BridgeState_desc, ROGUE_TYPE_BRIDGE)};
  static const char *const type_names[ROGUE_TYPES] = {PEER_TYPE_POSE,       PEER_TYPE_JOINT,
                                                      PEER_TYPE_STATE,      ROGUE_TYPE_OPERATING,
                                                      ROGUE_TYPE_REQUEST,   ROGUE_TYPE_BRIDGE};
  for (int k = 0; k < ROGUE_TYPES; k++)
    if (desc[k] == NULL) return set_error(dds, "descriptors", DDS_RETCODE_OUT_OF_RESOURCES);
  if (peer_dds_participant(dds, opt) != 0) return -1;
  dds_return_t grc = dds_get_guid(dds->participant, &parts->self);
  if (grc < 0) return set_error(dds, "participant guid", grc);

  /* Writers as a ROS 2 node's defaults (they match reliable and best-effort
     readers); readers BEST_EFFORT (they match either kind of writer). */
  dds_qos_t *wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_ignorelocal(wq, DDS_IGNORELOCAL_PARTICIPANT);
  peer_qos_xcdr1(wq);
  dds_qos_t *rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_ignorelocal(rq, DDS_IGNORELOCAL_PARTICIPANT);
  peer_qos_xcdr1(rq);
  int rc = 0;
  for (int i = 0; i < ROGUE_TOPICS && rc == 0; i++) {
    rogue_topic *t = &topics[i];
    snprintf(t->name, PEER_TOPIC_MAX, "rt%s%s", opt->prefix, rogue_specs[i].suffix);
    t->type_name = type_names[rogue_specs[i].type];
    t->topic = dds_create_topic(dds->participant, desc[rogue_specs[i].type], t->name, NULL, NULL);
    if (t->topic < 0) {
      rc = set_error(dds, t->name, t->topic);
      break;
    }
    dds_listener_t *l = dds_create_listener(t);
    dds_lset_data_available(l, on_data);
    t->reader = dds_create_reader(dds->participant, t->topic, rq, l);
    dds_delete_listener(l);
    if (t->reader < 0) rc = set_error(dds, t->name, t->reader);
    if (rc == 0 && rogue_specs[i].forge != FORGE_NONE) {
      t->writer = dds_create_writer(dds->participant, t->topic, wq, NULL);
      if (t->writer < 0) rc = set_error(dds, t->name, t->writer);
    }
  }
  dds_delete_qos(wq);
  dds_delete_qos(rq);
  if (rc == 0) {
    parts->reader = dds_create_reader(dds->participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
    if (parts->reader < 0) rc = set_error(dds, "DCPSParticipant reader", parts->reader);
  }
  return rc;
}

static void set_header(struct std_msgs_msg_Header *h, peer_stamp stamp, const char *frame_id) {
  h->stamp.sec = stamp.sec;
  h->stamp.nanosec = stamp.nanosec;
  h->frame_id = (char *)frame_id; /* written, never freed */
}

static dds_return_t write_forged(const rogue_topic *t, forge_kind forge, int arm) {
  const peer_stamp now = peer_now_stamp();
  switch (forge) {
    case FORGE_SERVO:
    case FORGE_MEASURED: {
      geometry_msgs_msg_PoseStamped msg;
      memset(&msg, 0, sizeof msg);
      set_header(&msg.header, now, "base");
      msg.pose.position.x = rogue_position[arm][0];
      msg.pose.position.y = rogue_position[arm][1];
      msg.pose.position.z = rogue_position[arm][2];
      msg.pose.orientation.w = 1.0;
      return dds_write(t->writer, &msg);
    }
    case FORGE_JAW: {
      sensor_msgs_msg_JointState msg;
      memset(&msg, 0, sizeof msg);
      set_header(&msg.header, now, "");
      char *names[1] = {"jaw"};
      double pos[1] = {rogue_jaw};
      msg.name._length = msg.name._maximum = 1;
      msg.name._buffer = names;
      msg.position._length = msg.position._maximum = 1;
      msg.position._buffer = pos;
      return dds_write(t->writer, &msg);
    }
    case FORGE_OPERATING: {
      crtk_msgs_msg_OperatingState msg;
      memset(&msg, 0, sizeof msg);
      set_header(&msg.header, now, "");
      msg.state = "ENABLED";
      msg.is_homed = true;
      msg.is_busy = false;
      return dds_write(t->writer, &msg);
    }
    case FORGE_NONE: break;
  }
  return DDS_RETCODE_OK;
}

static void poll_matches(rogue_topic topics[ROGUE_TOPICS]) {
  dds_instance_handle_t ih[ROGUE_MATCH_MAX];
  for (int i = 0; i < ROGUE_TOPICS; i++) {
    rogue_topic *t = &topics[i];
    if (t->writer > 0) {
      dds_publication_matched_status_t st;
      if (dds_get_publication_matched_status(t->writer, &st) == DDS_RETCODE_OK) {
        t->matched_readers = st.current_count;
        t->total_matched_readers = st.total_count;
      }
      if (t->matched_readers > t->max_matched_readers) t->max_matched_readers = t->matched_readers;
      dds_return_t n = dds_get_matched_subscriptions(t->writer, ih, ROGUE_MATCH_MAX);
      for (dds_return_t k = 0; k < n && k < ROGUE_MATCH_MAX; k++) {
        dds_builtintopic_endpoint_t *e = dds_get_matched_subscription_data(t->writer, ih[k]);
        if (e == NULL) continue;
        name_set_add(&t->reader_types, e->type_name);
        dds_builtintopic_free_endpoint(e);
      }
    }
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(t->reader, &st) == DDS_RETCODE_OK) {
      t->matched_writers = st.current_count;
      t->total_matched_writers = st.total_count;
    }
    if (t->matched_writers > t->max_matched_writers) t->max_matched_writers = t->matched_writers;
    dds_return_t n = dds_get_matched_publications(t->reader, ih, ROGUE_MATCH_MAX);
    for (dds_return_t k = 0; k < n && k < ROGUE_MATCH_MAX; k++) {
      dds_builtintopic_endpoint_t *e = dds_get_matched_publication_data(t->reader, ih[k]);
      if (e == NULL) continue;
      name_set_add(&t->writer_types, e->type_name);
      dds_builtintopic_free_endpoint(e);
    }
  }
}

static void poll_participants(rogue_participants *p) {
  void *samples[ROGUE_MAX_PARTICIPANTS];
  dds_sample_info_t infos[ROGUE_MAX_PARTICIPANTS];
  samples[0] = NULL;
  dds_return_t n = dds_read(p->reader, samples, infos, ROGUE_MAX_PARTICIPANTS, ROGUE_MAX_PARTICIPANTS);
  if (n <= 0) return;
  for (dds_return_t i = 0; i < n; i++) {
    const dds_builtintopic_participant_t *s = samples[i];
    if (memcmp(&s->key, &p->self, sizeof p->self) == 0) continue;
    bool known = false;
    for (size_t k = 0; k < p->n && !known; k++) known = memcmp(&p->seen[k], &s->key, sizeof s->key) == 0;
    if (known) continue;
    if (p->n == ROGUE_MAX_PARTICIPANTS) {
      p->overflow = true;
      continue;
    }
    p->seen[p->n++] = s->key;
    char *name = NULL;
    if (infos[i].valid_data && s->qos != NULL && dds_qget_entity_name(s->qos, &name) && name != NULL) {
      name_set_add(&p->names, name);
      dds_free(name);
    }
  }
  dds_return_loan(p->reader, samples, n);
}

/* Remote text (participant names) is escaped; the rest is the peer's own ASCII. */
static void jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *c = (const unsigned char *)(s ? s : ""); *c; c++) {
    if (*c == '"' || *c == '\\')
      fprintf(f, "\\%c", *c);
    else if (*c < 0x20 || *c >= 0x7f)
      fprintf(f, "\\u%04x", *c);
    else
      fputc(*c, f);
  }
  fputc('"', f);
}

static void jnames(FILE *f, const name_set *s) {
  fputc('[', f);
  for (size_t k = 0; k < s->n; k++) {
    if (k) fputs(", ", f);
    jstr(f, s->v[k]);
  }
  fputc(']', f);
}

static int write_report(const char *path, const peer_options *opt, const char *version_line, double rate,
                        double ran_s, uint64_t cycles, rogue_topic topics[ROGUE_TOPICS],
                        const rogue_participants *parts) {
  FILE *f = fopen(path, "w");
  if (f == NULL) return -1;
  uint64_t written = 0, received = 0, write_errors = 0;
  uint32_t matched_readers = 0, matched_writers = 0;
  for (int i = 0; i < ROGUE_TOPICS; i++) {
    written += topics[i].written;
    write_errors += topics[i].write_errors;
    received += atomic_load(&topics[i].received);
    matched_readers += topics[i].total_matched_readers;
    matched_writers += topics[i].total_matched_writers;
  }
  fprintf(f, "{\n  \"peer\": \"%s\",\n  \"mode\": \"rogue\",\n", version_line);
  fprintf(f, "  \"options\": {\"domain\": %u, \"prefix\": \"%s\", \"loopback\": %s, \"rate_hz\": %.17g},\n",
          opt->domain, opt->prefix, opt->loopback ? "true" : "false", rate);
  fprintf(f, "  \"ran_s\": %.3f,\n  \"cycles\": %llu,\n", ran_s, (unsigned long long)cycles);
  fprintf(f, "  \"participants_discovered\": %zu,\n  \"participants_overflow\": %s,\n  \"participant_names\": ",
          parts->n, parts->overflow ? "true" : "false");
  jnames(f, &parts->names);
  fprintf(f, ",\n  \"totals\": {\"written\": %llu, \"write_errors\": %llu, \"matched_readers\": %u, "
             "\"received\": %llu, \"matched_writers\": %u},\n",
          (unsigned long long)written, (unsigned long long)write_errors, matched_readers,
          (unsigned long long)received, matched_writers);
  fputs("  \"topics\": [", f);
  for (int i = 0; i < ROGUE_TOPICS; i++) {
    const rogue_topic *t = &topics[i];
    fprintf(f, "%s\n    {\"topic\": \"%s\", \"type_name\": \"%s\", \"forged\": %s, ", i ? "," : "", t->name,
            t->type_name, t->writer > 0 ? "true" : "false");
    if (t->writer > 0) {
      fprintf(f, "\"written\": %llu, \"write_errors\": %llu, \"matched_readers\": %u, "
                 "\"max_matched_readers\": %u, \"total_matched_readers\": %u, \"reader_type_names\": ",
              (unsigned long long)t->written, (unsigned long long)t->write_errors, t->matched_readers,
              t->max_matched_readers, t->total_matched_readers);
      jnames(f, &t->reader_types);
      fputs(", ", f);
    }
    fprintf(f, "\"received\": %llu, \"matched_writers\": %u, \"max_matched_writers\": %u, "
               "\"total_matched_writers\": %u, \"writer_type_names\": ",
            (unsigned long long)atomic_load(&t->received), t->matched_writers, t->max_matched_writers,
            t->total_matched_writers);
    jnames(f, &t->writer_types);
    fputc('}', f);
  }
  fputs("\n  ]\n}\n", f);
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}

static void sleep_until_mono(double t) {
  struct timespec ts;
  ts.tv_sec = (time_t)t;
  ts.tv_nsec = (long)((t - (double)ts.tv_sec) * 1e9);
  if (ts.tv_nsec < 0) ts.tv_nsec = 0;
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
}

int peer_rogue_run(const peer_options *opt, const char *version_line, volatile sig_atomic_t *stop) {
  static rogue_topic topics[ROGUE_TOPICS]; /* the listeners' arguments: outlive the readers */
  static rogue_participants parts;
  memset(topics, 0, sizeof topics);
  memset(&parts, 0, sizeof parts);
  const double rate = opt->rate_set ? opt->rate : 200.0;
  const double run_for = opt->run_for < 0 ? 5.0 : opt->run_for;
  const double period = 1.0 / rate;
  peer_dds dds;
  memset(&dds, 0, sizeof dds);
  int rc = open_entities(&dds, opt, topics, &parts);
  if (rc == 0 && opt->verbose)
    fprintf(stderr, "%s: rogue on domain %u, %d topics, %.0f Hz for %.1f s\n", version_line, opt->domain,
            ROGUE_TOPICS, rate, run_for);
  const double start = peer_now_monotonic();
  double ran_s = 0.0, next_poll = 0.0;
  uint64_t cycles = 0;
  for (uint64_t k = 0; rc == 0 && !*stop; k++) {
    const double t = (double)k * period;
    if (t > run_for) break;
    sleep_until_mono(start + t);
    for (int i = 0; i < ROGUE_TOPICS; i++) {
      rogue_topic *tp = &topics[i];
      if (tp->writer <= 0) continue;
      /* A failed write (none expected: nothing blocks a volatile KEEP_LAST 1
         writer) is counted, not fatal: the run is about what gets through. */
      if (write_forged(tp, rogue_specs[i].forge, rogue_specs[i].arm) < 0)
        tp->write_errors++;
      else
        tp->written++;
    }
    if (t >= next_poll) {
      poll_matches(topics);
      poll_participants(&parts);
      next_poll = t + 0.1;
    }
    cycles++;
    ran_s = t;
  }
  if (rc == 0) {
    /* Late answers and matches, then the final counts. */
    sleep_until_mono(peer_now_monotonic() + 0.3);
    poll_matches(topics);
    poll_participants(&parts);
  }
  if (rc != 0) fprintf(stderr, "lapsurgie-cyclone-peer: DDS error: %s\n", dds.error);
  if (rc == 0 && opt->verbose) {
    uint64_t received = 0;
    uint32_t readers = 0, writers = 0;
    for (int i = 0; i < ROGUE_TOPICS; i++) {
      received += atomic_load(&topics[i].received);
      readers += topics[i].total_matched_readers;
      writers += topics[i].total_matched_writers;
    }
    fprintf(stderr, "rogue: ran %.2f s; %zu participants discovered; matched %u readers, %u writers; "
                    "%llu samples received\n",
            ran_s, parts.n, readers, writers, (unsigned long long)received);
  }
  /* Deleting the participant deletes the readers and waits for their listeners. */
  if (dds.participant > 0) dds_delete(dds.participant);
  if (dds.domain > 0) dds_delete(dds.domain);
  if (rc == 0 && opt->report != NULL &&
      write_report(opt->report, opt, version_line, rate, ran_s, cycles, topics, &parts) != 0) {
    fprintf(stderr, "lapsurgie-cyclone-peer: cannot write %s\n", opt->report);
    rc = -1;
  }
  for (int i = 0; i < ROGUE_TOPICS; i++) {
    name_set_clear(&topics[i].reader_types);
    name_set_clear(&topics[i].writer_types);
  }
  name_set_clear(&parts.names);
  return rc == 0 ? 0 : 1;
}
