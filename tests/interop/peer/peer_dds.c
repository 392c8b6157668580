/* Cyclone DDS entities of the peer. Types come from idlc's C output of the
 * console's own IDL (devices/idl); idlc names them as IDL does
 * (geometry_msgs::msg::PoseStamped), so each topic descriptor is copied and
 * given the ROS 2 wire name (geometry_msgs::msg::dds_::PoseStamped_), as
 * rosidl_typesupport does for rmw_cyclonedds. idlc runs with -t: no XTypes
 * type information (rmw_cyclonedds sends none either). Every writer and
 * reader is restricted to XCDR1, the encoding of ROS 2 and Fast DDS 2.9. */
#include <stdlib.h>
#include <string.h>

#include "peer_dds.h"

#include "geometry_msgs/msg/PoseStamped.h"
#include "lapsurgie_msgs/msg/ConsoleState.h"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/Joy.h"

static int fail(peer_dds *dds, const char *what, dds_return_t rc) {
  snprintf(dds->error, sizeof dds->error, "%s: %s", what, dds_strretcode(rc));
  return -1;
}

/* A copy of idlc's descriptor under the ROS 2 type name, in static storage:
 * Cyclone may refer to it for the life of the process. */
enum { DESCRIPTOR_SLOTS = 8 };
static dds_topic_descriptor_t descriptor_slots[DESCRIPTOR_SLOTS];
static int descriptor_slots_used;

const dds_topic_descriptor_t *peer_ros2_descriptor(const dds_topic_descriptor_t *src,
                                                   const char *ros2_name) {
  if (descriptor_slots_used == DESCRIPTOR_SLOTS) return NULL;
  dds_topic_descriptor_t *d = &descriptor_slots[descriptor_slots_used++];
  memcpy(d, src, sizeof *d);
  d->m_typename = ros2_name;
  return d;
}

void peer_qos_xcdr1(dds_qos_t *q) {
  const dds_data_representation_id_t xcdr1[1] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
}

/* ---- listeners (Cyclone's receive threads) ---- */

#define TAKE_MAX 16

static void pose_to_arrays(const geometry_msgs_msg_PoseStamped *m, double p[3], double q[4]) {
  p[0] = m->pose.position.x;
  p[1] = m->pose.position.y;
  p[2] = m->pose.position.z;
  q[0] = m->pose.orientation.x;
  q[1] = m->pose.orientation.y;
  q[2] = m->pose.orientation.z;
  q[3] = m->pose.orientation.w;
}

static void on_pose(dds_entity_t reader, void *arg) {
  peer_reader_ctx *c = arg;
  peer_record *rec = c->dds->rec;
  int arm = (c->id == R_LEFT_SERVO || c->id == R_LEFT_SETPOINT) ? PEER_LEFT : PEER_RIGHT;
  pose_stats *s = (c->id == R_LEFT_SERVO || c->id == R_RIGHT_SERVO) ? &rec->servo[arm]
                                                                    : &rec->setpoint[arm];
  void *samples[TAKE_MAX];
  dds_sample_info_t infos[TAKE_MAX];
  for (;;) {
    samples[0] = NULL;
    dds_return_t n = dds_take(reader, samples, infos, TAKE_MAX, TAKE_MAX);
    if (n <= 0) break;
    double now = peer_now_system();
    for (dds_return_t i = 0; i < n; i++) {
      if (!infos[i].valid_data) continue;
      const geometry_msgs_msg_PoseStamped *m = samples[i];
      double p[3], q[4];
      pose_to_arrays(m, p, q);
      peer_stamp st = {m->header.stamp.sec, m->header.stamp.nanosec};
      peer_record_pose(rec, s, arm, st, m->header.frame_id, p, q, now, true);
    }
    dds_return_loan(reader, samples, n);
  }
}

static void on_state(dds_entity_t reader, void *arg) {
  peer_reader_ctx *c = arg;
  peer_record *rec = c->dds->rec;
  void *samples[TAKE_MAX];
  dds_sample_info_t infos[TAKE_MAX];
  for (;;) {
    samples[0] = NULL;
    dds_return_t n = dds_take(reader, samples, infos, TAKE_MAX, TAKE_MAX);
    if (n <= 0) break;
    pthread_mutex_lock(&rec->lock);
    for (dds_return_t i = 0; i < n; i++) {
      if (!infos[i].valid_data) continue;
      const lapsurgie_msgs_msg_ConsoleState *m = samples[i];
      state_stats *s = &rec->state;
      s->received++;
      for (uint32_t k = 0; k < m->arms._length; k++) {
        const lapsurgie_msgs_msg_ArmStatus *a = &m->arms._buffer[k];
        name_set_add(&s->states_all, a->state);
        for (int arm = 0; arm < PEER_ARMS; arm++)
          if (a->arm != NULL && strcmp(a->arm, peer_arm_names[arm]) == 0)
            name_set_add(&s->states_by_arm[arm], a->state);
      }
      name_set_add(&s->robot_states, m->robot_state);
      free(s->last_status_text);
      s->last_status_text = strdup(m->status_text ? m->status_text : "");
    }
    pthread_mutex_unlock(&rec->lock);
    dds_return_loan(reader, samples, n);
  }
}

/* ---- entities ---- */

int peer_dds_participant(peer_dds *dds, const peer_options *opt) {
  if (opt->loopback) {
    /* Loopback only, unicast discovery: independent of the machine's network. */
    static const char config[] =
        "<CycloneDDS><Domain id=\"any\"><General>"
        "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General>"
        "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
        "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
        "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
        "</Domain></CycloneDDS>";
    dds->domain = dds_create_domain(opt->domain, config);
    if (dds->domain < 0) return fail(dds, "create domain", dds->domain);
  }
  dds_qos_t *pq = dds_create_qos();
  dds_qset_entity_name(pq, "lapsurgie-cyclone-peer");
  dds->participant = dds_create_participant(opt->domain, pq, NULL);
  dds_delete_qos(pq);
  if (dds->participant < 0) return fail(dds, "create participant", dds->participant);
  return 0;
}

int peer_dds_open(peer_dds *dds, const peer_options *opt, peer_record *rec) {
  memset(dds, 0, sizeof *dds);
  dds->rec = rec;
  const dds_topic_descriptor_t *pose =
      peer_ros2_descriptor(&geometry_msgs_msg_PoseStamped_desc, PEER_TYPE_POSE);
  const dds_topic_descriptor_t *joint =
      peer_ros2_descriptor(&sensor_msgs_msg_JointState_desc, PEER_TYPE_JOINT);
  const dds_topic_descriptor_t *joy = peer_ros2_descriptor(&sensor_msgs_msg_Joy_desc, PEER_TYPE_JOY);
  const dds_topic_descriptor_t *state =
      peer_ros2_descriptor(&lapsurgie_msgs_msg_ConsoleState_desc, PEER_TYPE_STATE);
  if (!pose || !joint || !joy || !state) return fail(dds, "descriptors", DDS_RETCODE_OUT_OF_RESOURCES);

  if (peer_dds_participant(dds, opt) != 0) return -1;

  /* ROS 2 defaults for the dVRK side: RELIABLE, VOLATILE, KEEP_LAST 1, no deadline. */
  dds_qos_t *wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 1);
  peer_qos_xcdr1(wq);
  dds_qos_t *rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 1);
  peer_qos_xcdr1(rq);

  static const char *const w_topics[W_COUNT] = {
      "rt/MTML/measured_cp",         "rt/MTMR/measured_cp",     "rt/MTML/gripper/measured_js",
      "rt/MTMR/gripper/measured_js", "rt/console/clutch",       "rt/console/operator_present",
      "rt/console/camera"};
  const dds_topic_descriptor_t *w_desc[W_COUNT] = {pose, pose, joint, joint, joy, joy, joy};
  const char *w_type[W_COUNT] = {PEER_TYPE_POSE,  PEER_TYPE_POSE, PEER_TYPE_JOINT, PEER_TYPE_JOINT,
                                 PEER_TYPE_JOY,   PEER_TYPE_JOY,  PEER_TYPE_JOY};
  /* The console's events (pedals) as cisst-ros publishes them, "latched":
     RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 100. */
  dds_qos_t *eq = dds_create_qos();
  dds_qset_reliability(eq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(eq, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(eq, DDS_HISTORY_KEEP_LAST, 100);
  peer_qos_xcdr1(eq);
  int rc = 0;
  for (int w = 0; w < W_COUNT && rc == 0; w++) {
    snprintf(dds->writer_topic[w], PEER_TOPIC_MAX, "%s", w_topics[w]);
    dds->writer_type[w] = w_type[w];
    dds_entity_t t = dds_create_topic(dds->participant, w_desc[w], w_topics[w], NULL, NULL);
    if (t < 0) rc = fail(dds, w_topics[w], t);
    const bool is_event = w_desc[w] == joy;
    if (rc == 0) dds->writers[w] = dds_create_writer(dds->participant, t, is_event ? eq : wq, NULL);
    if (rc == 0 && dds->writers[w] < 0) rc = fail(dds, w_topics[w], dds->writers[w]);
  }

  static const char *const r_suffix[R_COUNT] = {"/left/servo_cp", "/right/servo_cp",
                                                "/left/tool/setpoint_cp",
                                                "/right/tool/setpoint_cp", "/console/state"};
  for (int r = 0; r < R_COUNT && rc == 0; r++) {
    snprintf(dds->reader_topic[r], PEER_TOPIC_MAX, "rt%s%s", opt->prefix, r_suffix[r]);
    bool is_state = r == R_STATE;
    dds->reader_type[r] = is_state ? PEER_TYPE_STATE : PEER_TYPE_POSE;
    dds->ctx[r].dds = dds;
    dds->ctx[r].id = r;
    dds_entity_t t = dds_create_topic(dds->participant, is_state ? state : pose,
                                      dds->reader_topic[r], NULL, NULL);
    if (t < 0) {
      rc = fail(dds, dds->reader_topic[r], t);
      break;
    }
    dds_listener_t *l = dds_create_listener(&dds->ctx[r]);
    dds_lset_data_available(l, is_state ? on_state : on_pose);
    dds->readers[r] = dds_create_reader(dds->participant, t, rq, l);
    dds_delete_listener(l);
    if (dds->readers[r] < 0) rc = fail(dds, dds->reader_topic[r], dds->readers[r]);
  }
  dds_delete_qos(wq);
  dds_delete_qos(eq);
  dds_delete_qos(rq);
  return rc;
}

void peer_dds_close(peer_dds *dds) {
  /* Readers first, so no listener runs while the rest goes. */
  for (int r = 0; r < R_COUNT; r++)
    if (dds->readers[r] > 0) dds_delete(dds->readers[r]);
  if (dds->participant > 0) dds_delete(dds->participant);
  if (dds->domain > 0) dds_delete(dds->domain);
  for (int w = 0; w < W_COUNT; w++) name_set_clear(&dds->reader_types[w]);
  for (int r = 0; r < R_COUNT; r++) name_set_clear(&dds->writer_types[r]);
}

static void set_header(struct std_msgs_msg_Header *h, peer_stamp stamp, const char *frame_id) {
  h->stamp.sec = stamp.sec;
  h->stamp.nanosec = stamp.nanosec;
  h->frame_id = (char *)frame_id; /* written, never freed */
}

static int wrote(peer_dds *dds, int w, dds_return_t rc) {
  if (rc < 0) return fail(dds, dds->writer_topic[w], rc);
  dds->written[w]++;
  return 0;
}

int peer_write_pose(peer_dds *dds, int arm, const peer_master_out *m, peer_stamp stamp) {
  geometry_msgs_msg_PoseStamped msg;
  memset(&msg, 0, sizeof msg);
  set_header(&msg.header, stamp, peer_master_frame_ids[arm]);
  msg.pose.position.x = m->p[0];
  msg.pose.position.y = m->p[1];
  msg.pose.position.z = m->p[2];
  msg.pose.orientation.x = m->q[0];
  msg.pose.orientation.y = m->q[1];
  msg.pose.orientation.z = m->q[2];
  msg.pose.orientation.w = m->q[3];
  int w = arm == PEER_LEFT ? W_MTML_CP : W_MTMR_CP;
  return wrote(dds, w, dds_write(dds->writers[w], &msg));
}

int peer_write_gripper(peer_dds *dds, int arm, double position, peer_stamp stamp) {
  sensor_msgs_msg_JointState msg;
  memset(&msg, 0, sizeof msg);
  set_header(&msg.header, stamp, "");
  char *names[1] = {"gripper"};
  double pos[1] = {position};
  msg.name._length = msg.name._maximum = 1;
  msg.name._buffer = names;
  msg.position._length = msg.position._maximum = 1;
  msg.position._buffer = pos;
  int w = arm == PEER_LEFT ? W_MTML_GRIPPER : W_MTMR_GRIPPER;
  return wrote(dds, w, dds_write(dds->writers[w], &msg));
}

int peer_write_joy(peer_dds *dds, int which, bool pressed, peer_stamp stamp) {
  sensor_msgs_msg_Joy msg;
  memset(&msg, 0, sizeof msg);
  set_header(&msg.header, stamp, "");
  int32_t buttons[1] = {pressed ? 1 : 0};
  msg.buttons._length = msg.buttons._maximum = 1;
  msg.buttons._buffer = buttons;
  int w = W_CLUTCH + which;
  return wrote(dds, w, dds_write(dds->writers[w], &msg));
}

#define MATCH_MAX 16

int peer_dds_poll_matches(peer_dds *dds) {
  dds_instance_handle_t ih[MATCH_MAX];
  for (int w = 0; w < W_COUNT; w++) {
    dds_return_t n = dds_get_matched_subscriptions(dds->writers[w], ih, MATCH_MAX);
    if (n < 0) return fail(dds, dds->writer_topic[w], n);
    dds->matched_readers[w] = (uint32_t)n;
    for (dds_return_t i = 0; i < n && i < MATCH_MAX; i++) {
      dds_builtintopic_endpoint_t *e = dds_get_matched_subscription_data(dds->writers[w], ih[i]);
      if (e == NULL) continue; /* gone meanwhile */
      name_set_add(&dds->reader_types[w], e->type_name);
      dds_builtintopic_free_endpoint(e);
    }
  }
  for (int r = 0; r < R_COUNT; r++) {
    dds_return_t n = dds_get_matched_publications(dds->readers[r], ih, MATCH_MAX);
    if (n < 0) return fail(dds, dds->reader_topic[r], n);
    dds->matched_writers[r] = (uint32_t)n;
    for (dds_return_t i = 0; i < n && i < MATCH_MAX; i++) {
      dds_builtintopic_endpoint_t *e = dds_get_matched_publication_data(dds->readers[r], ih[i]);
      if (e == NULL) continue;
      name_set_add(&dds->writer_types[r], e->type_name);
      dds_builtintopic_free_endpoint(e);
    }
  }
  return 0;
}

bool peer_dds_console_matched(const peer_dds *dds) {
  for (int w = 0; w < W_COUNT; w++)
    if (dds->matched_readers[w] == 0) return false;
  return dds->matched_writers[R_LEFT_SERVO] > 0 || dds->matched_writers[R_RIGHT_SERVO] > 0;
}
