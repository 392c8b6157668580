/* The peer's Cyclone DDS entities: the dVRK-side writers and the watchers of
 * the console's commands. */
#ifndef LAPSURGIE_PEER_DDS_H
#define LAPSURGIE_PEER_DDS_H

#include "dds/dds.h"
#include "peer.h"

enum {
  W_MTML_CP,
  W_MTMR_CP,
  W_MTML_GRIPPER,
  W_MTMR_GRIPPER,
  W_CLUTCH,
  W_OPERATOR,
  W_CAMERA,
  W_COUNT
};
enum { R_LEFT_SERVO, R_RIGHT_SERVO, R_LEFT_SETPOINT, R_RIGHT_SETPOINT, R_STATE, R_COUNT };
enum { PEER_JOY_CLUTCH = 0, PEER_JOY_OPERATOR = 1, PEER_JOY_CAMERA = 2 };

#define PEER_TOPIC_MAX 160

struct peer_dds;
typedef struct peer_reader_ctx {
  struct peer_dds *dds;
  int id;
} peer_reader_ctx;

typedef struct peer_dds {
  dds_entity_t domain;
  dds_entity_t participant;
  dds_entity_t writers[W_COUNT];
  char writer_topic[W_COUNT][PEER_TOPIC_MAX];
  const char *writer_type[W_COUNT];
  uint64_t written[W_COUNT];
  uint32_t matched_readers[W_COUNT];
  name_set reader_types[W_COUNT]; /* type names of the matched remote readers */
  dds_entity_t readers[R_COUNT];
  char reader_topic[R_COUNT][PEER_TOPIC_MAX];
  const char *reader_type[R_COUNT];
  uint32_t matched_writers[R_COUNT];
  name_set writer_types[R_COUNT]; /* type names of the matched remote writers */
  peer_reader_ctx ctx[R_COUNT];
  peer_record *rec;
  char error[256];
} peer_dds;

/* 0 on success; -1 with dds->error set. */
int peer_dds_open(peer_dds *dds, const peer_options *opt, peer_record *rec);
void peer_dds_close(peer_dds *dds);
/* Only the domain (--loopback) and participant of dds; 0 or -1 with error. */
int peer_dds_participant(peer_dds *dds, const peer_options *opt);
/* A copy of idlc's descriptor under a ROS 2 type name (static storage, a
 * few slots); NULL when none is left. */
const dds_topic_descriptor_t *peer_ros2_descriptor(const dds_topic_descriptor_t *src,
                                                   const char *ros2_name);
/* Restricts a QoS to XCDR1, the encoding of ROS 2 and Fast DDS 2.9. */
void peer_qos_xcdr1(dds_qos_t *q);

int peer_write_pose(peer_dds *dds, int arm, const peer_master_out *m, peer_stamp stamp);
int peer_write_gripper(peer_dds *dds, int arm, double position, peer_stamp stamp);
int peer_write_joy(peer_dds *dds, int which, bool pressed, peer_stamp stamp);

/* Refreshes matched counts and remote type names; 0 or -1 with error. */
int peer_dds_poll_matches(peer_dds *dds);
/* Every master-side writer has a reader and some servo_cp has a writer. */
bool peer_dds_console_matched(const peer_dds *dds);

#endif
