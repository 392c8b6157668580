/* The peer's Cyclone DDS entities on its two domains. The unitree_hg types
 * come from idlc's C output of devices/idl/unitree_hg, whose IDL spells the
 * dds_ module, so idlc's type names already are the robot's
 * (unitree_hg::msg::dds_::LowCmd_). The ROS 2 types (devices/idl) are named
 * by idlc as the IDL does (geometry_msgs::msg::PoseStamped): their
 * descriptors are copied under the ROS 2 wire names, as the dVRK peer does.
 * Every endpoint is XCDR1 only (the robot's Cyclone 0.10 and ROS 2 both use
 * it for these @final types). Writers: RELIABLE, KEEP_LAST 1, VOLATILE (the
 * defaults of Unitree's and ROS 2's publishers); readers: BEST_EFFORT, no
 * deadline, so they match every writer of those two kinds. */
#include <stdlib.h>
#include <string.h>

#include "g1_peer.h"

#include "crtk_msgs/msg/OperatingState.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "sensor_msgs/msg/JointState.h"
#include "unitree_hg/msg/LowCmd_.h"
#include "unitree_hg/msg/LowState_.h"

static int fail(g1_dds *dds, const char *what, dds_return_t rc) {
  snprintf(dds->error, sizeof dds->error, "%s: %s", what, dds_strretcode(rc));
  return -1;
}

/* Static storage: Cyclone may refer to a descriptor for the life of the process. */
static dds_topic_descriptor_t renamed[3];

static const dds_topic_descriptor_t *ros2(int slot, const dds_topic_descriptor_t *src,
                                          const char *ros2_name) {
  memcpy(&renamed[slot], src, sizeof renamed[slot]);
  renamed[slot].m_typename = ros2_name;
  return &renamed[slot];
}

static void set_xcdr1(dds_qos_t *q) {
  const dds_data_representation_id_t xcdr1[1] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
}

/* Loopback only, no multicast, unicast discovery to the well-known ports on
 * 127.0.0.1: the configuration of the dVRK peer, which finds the console's
 * Fast DDS participants started with their loopback setting. Those announce
 * themselves over shared memory only, so a Fast DDS participant that starts
 * after the peer is found at the peer's next SPDP round: every second, not
 * Cyclone's default 30 s. */
static const char loopback_config[] =
    "<CycloneDDS><Domain id=\"any\"><General>"
    "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
    "<SPDPInterval>1 s</SPDPInterval>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

static int open_participant(g1_dds *dds, int side, uint32_t domain, bool loopback) {
  if (loopback) {
    dds->domain[side] = dds_create_domain(domain, loopback_config);
    if (dds->domain[side] < 0) return fail(dds, "create domain", dds->domain[side]);
  }
  dds_qos_t *pq = dds_create_qos();
  dds_qset_entity_name(pq, side == 0 ? "lapsurgie-g1-peer robot" : "lapsurgie-g1-peer console");
  dds->participant[side] = dds_create_participant(domain, pq, NULL);
  dds_delete_qos(pq);
  if (dds->participant[side] < 0) return fail(dds, "create participant", dds->participant[side]);
  return 0;
}

int g1_dds_open(g1_peer *g) {
  g1_dds *dds = &g->dds;
  const g1_options *o = &g->opt;
  memset(dds, 0, sizeof *dds);
  if (strcmp(unitree_hg_msg_dds__LowCmd__desc.m_typename, G1_TYPE_LOWCMD) != 0 ||
      strcmp(unitree_hg_msg_dds__LowState__desc.m_typename, G1_TYPE_LOWSTATE) != 0)
    return fail(dds, "idlc type names are not unitree_hg::msg::dds_::*_", DDS_RETCODE_ERROR);
  const dds_topic_descriptor_t *pose = ros2(0, &geometry_msgs_msg_PoseStamped_desc, G1_TYPE_POSE);
  const dds_topic_descriptor_t *joint = ros2(1, &sensor_msgs_msg_JointState_desc, G1_TYPE_JOINT);
  const dds_topic_descriptor_t *opstate =
      ros2(2, &crtk_msgs_msg_OperatingState_desc, G1_TYPE_OPSTATE);

  if (open_participant(dds, 0, o->robot_domain, o->loopback) != 0) return -1;
  if (open_participant(dds, 1, o->console_domain, o->loopback) != 0) return -1;

  struct spec {
    const char *name; /* "rt/..." or a suffix after rt<prefix> */
    bool prefixed;
    const dds_topic_descriptor_t *desc;
    const char *type_name;
    int side;
    bool writer; /* in the G1 role; --echo-arm-sdk turns every end round */
    dds_on_data_available_fn on_data, on_data_echo;
  };
  const struct spec specs[T_COUNT] = {
      {"rt/lowstate", false, &unitree_hg_msg_dds__LowState__desc, G1_TYPE_LOWSTATE, 0, true, NULL,
       g1_on_lowstate},
      {"rt/arm_sdk", false, &unitree_hg_msg_dds__LowCmd__desc, G1_TYPE_LOWCMD, 0, false,
       g1_on_arm_sdk, NULL},
      {"/left/servo_cp", true, pose, G1_TYPE_POSE, 1, true, NULL, g1_on_servo_cp},
      {"/right/servo_cp", true, pose, G1_TYPE_POSE, 1, true, NULL, g1_on_servo_cp},
      {"/left/measured_cp", true, pose, G1_TYPE_POSE, 1, false, g1_on_measured_cp, NULL},
      {"/right/measured_cp", true, pose, G1_TYPE_POSE, 1, false, g1_on_measured_cp, NULL},
      {"/left/measured_js", true, joint, G1_TYPE_JOINT, 1, false, g1_on_measured_js, NULL},
      {"/right/measured_js", true, joint, G1_TYPE_JOINT, 1, false, g1_on_measured_js, NULL},
      {"/robot/operating_state", true, opstate, G1_TYPE_OPSTATE, 1, false, g1_on_operating_state,
       NULL},
  };

  dds_qos_t *wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 1);
  set_xcdr1(wq);
  /* Depth 32: every arm_sdk sample is recorded, even when two arrive together. */
  dds_qos_t *rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 32);
  set_xcdr1(rq);

  int rc = 0;
  for (int i = 0; i < T_COUNT && rc == 0; i++) {
    const struct spec *s = &specs[i];
    g1_endpoint *e = &dds->ep[i];
    e->peer = g;
    e->id = i;
    if (s->prefixed)
      snprintf(e->topic, sizeof e->topic, "rt%s%s", o->prefix, s->name);
    else
      snprintf(e->topic, sizeof e->topic, "%s", s->name);
    e->type_name = s->type_name;
    e->writer = s->writer != o->echo;
    dds_entity_t t = dds_create_topic(dds->participant[s->side], s->desc, e->topic, NULL, NULL);
    if (t < 0) {
      rc = fail(dds, e->topic, t);
      break;
    }
    if (e->writer) {
      e->entity = dds_create_writer(dds->participant[s->side], t, wq, NULL);
    } else {
      dds_listener_t *l = dds_create_listener(e);
      dds_lset_data_available(l, o->echo ? s->on_data_echo : s->on_data);
      e->entity = dds_create_reader(dds->participant[s->side], t, rq, l);
      dds_delete_listener(l);
    }
    if (e->entity < 0) rc = fail(dds, e->topic, e->entity);
  }
  dds_delete_qos(wq);
  dds_delete_qos(rq);
  return rc;
}

void g1_dds_close(g1_dds *dds) {
  /* Readers first, so no listener runs while the rest goes. */
  for (int i = 0; i < T_COUNT; i++)
    if (!dds->ep[i].writer && dds->ep[i].entity > 0) dds_delete(dds->ep[i].entity);
  for (int s = 0; s < 2; s++) {
    if (dds->participant[s] > 0) dds_delete(dds->participant[s]);
    if (dds->domain[s] > 0) dds_delete(dds->domain[s]);
  }
  for (int i = 0; i < T_COUNT; i++)
    for (size_t k = 0; k < dds->ep[i].n_remote_types; k++) free(dds->ep[i].remote_types[k]);
}

int g1_write(g1_peer *g, int id, const void *msg) {
  dds_return_t rc = dds_write(g->dds.ep[id].entity, msg);
  return rc < 0 ? fail(&g->dds, g->dds.ep[id].topic, rc) : 0;
}

void g1_fill_pose_msg(void *pose_stamped, const g1_pose *p, const char *frame_id) {
  geometry_msgs_msg_PoseStamped *m = pose_stamped;
  memset(m, 0, sizeof *m);
  const double now = g1_now_system();
  m->header.stamp.sec = (int32_t)now;
  m->header.stamp.nanosec = (uint32_t)((now - (double)(int32_t)now) * 1e9);
  if (m->header.stamp.nanosec > 999999999u) m->header.stamp.nanosec = 999999999u;
  m->header.frame_id = (char *)frame_id; /* written, never freed */
  m->pose.position.x = p->p[0];
  m->pose.position.y = p->p[1];
  m->pose.position.z = p->p[2];
  m->pose.orientation.x = p->q[0];
  m->pose.orientation.y = p->q[1];
  m->pose.orientation.z = p->q[2];
  m->pose.orientation.w = p->q[3];
}

static void add_type(g1_endpoint *e, const char *name) {
  for (size_t k = 0; k < e->n_remote_types; k++)
    if (strcmp(e->remote_types[k], name) == 0) return;
  if (e->n_remote_types == G1_MAX_NAMES) {
    e->remote_types_overflow = true;
    return;
  }
  e->remote_types[e->n_remote_types++] = strdup(name);
}

#define MATCH_MAX 16

int g1_dds_poll_matches(g1_dds *dds) {
  dds_instance_handle_t ih[MATCH_MAX];
  for (int i = 0; i < T_COUNT; i++) {
    g1_endpoint *e = &dds->ep[i];
    dds_return_t n = e->writer ? dds_get_matched_subscriptions(e->entity, ih, MATCH_MAX)
                               : dds_get_matched_publications(e->entity, ih, MATCH_MAX);
    if (n < 0) return fail(dds, e->topic, n);
    e->matched = (uint32_t)n;
    if (e->matched > e->max_matched) e->max_matched = e->matched;
    for (dds_return_t k = 0; k < n && k < MATCH_MAX; k++) {
      dds_builtintopic_endpoint_t *b = e->writer ? dds_get_matched_subscription_data(e->entity, ih[k])
                                                 : dds_get_matched_publication_data(e->entity, ih[k]);
      if (b == NULL) continue; /* gone meanwhile */
      add_type(e, b->type_name);
      dds_builtintopic_free_endpoint(b);
    }
  }
  return 0;
}
