/* lapsurgie-cyclone-peer: an independent DDS peer (Eclipse Cyclone DDS, C
 * API) that plays dVRK's ROS 2 stack towards the console and watches the
 * console's commands. Shared declarations of its modules. */
#ifndef LAPSURGIE_PEER_H
#define LAPSURGIE_PEER_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* ROS 2 wire type names (rosidl: <pkg>::msg::dds_::<Name>_). */
#define PEER_TYPE_POSE "geometry_msgs::msg::dds_::PoseStamped_"
#define PEER_TYPE_JOINT "sensor_msgs::msg::dds_::JointState_"
#define PEER_TYPE_JOY "sensor_msgs::msg::dds_::Joy_"
#define PEER_TYPE_STATE "lapsurgie_msgs::msg::dds_::ConsoleState_"

enum { PEER_LEFT = 0, PEER_RIGHT = 1, PEER_ARMS = 2 };
extern const char *const peer_arm_names[PEER_ARMS];    /* "left", "right" */
extern const char *const peer_master_names[PEER_ARMS]; /* "MTML", "MTMR" */

/* ---- small containers (peer_record.c) ---- */
#define PEER_MAX_NAMES 8
typedef struct name_set {
  size_t n;
  char *v[PEER_MAX_NAMES];
  bool overflow;
} name_set;
void name_set_add(name_set *s, const char *name);
void name_set_clear(name_set *s);

typedef struct peer_stamp {
  int32_t sec;
  uint32_t nanosec;
} peer_stamp;

typedef struct stamp_list {
  peer_stamp *v;
  size_t n, cap;
} stamp_list;

typedef struct double_list {
  double *v;
  size_t n, cap;
} double_list;

/* What the peer saw on one received PoseStamped stream. */
typedef struct pose_stats {
  uint64_t received;
  uint64_t valid_pose;    /* finite and | |q| - 1 | < 1e-6 */
  uint64_t stamp_matched; /* header.stamp is one the peer sent for this arm */
  name_set frame_ids;
  double_list latency; /* reception - stamp, s, for the stamp-matched ones */
  bool have_first;
  double first[3], last[3];
  double max_displacement; /* largest |p - first| over finite positions */
} pose_stats;

typedef struct state_stats {
  uint64_t received;
  name_set states_all;
  name_set states_by_arm[PEER_ARMS];
  name_set robot_states;
  char *last_status_text;
} state_stats;

typedef struct peer_record {
  pthread_mutex_t lock;
  stamp_list sent[PEER_ARMS]; /* every master stamp sent, per arm, sorted */
  pose_stats servo[PEER_ARMS];
  pose_stats setpoint[PEER_ARMS];
  state_stats state;
} peer_record;

void peer_record_init(peer_record *r);
void peer_record_fini(peer_record *r);
/* Called before the sample with this stamp is written. */
void peer_record_sent(peer_record *r, int arm, peer_stamp stamp);
/* Called from reader listeners; `now` is the system clock in seconds. */
void peer_record_pose(peer_record *r, pose_stats *s, int arm, peer_stamp stamp,
                      const char *frame_id, const double p[3], const double q[4],
                      double now, bool match_stamps);
double peer_stamp_seconds(peer_stamp s);
peer_stamp peer_now_stamp(void);
double peer_now_system(void);
double peer_now_monotonic(void);

/* ---- options (cyclone_peer.c) ---- */
typedef struct peer_options {
  uint32_t domain;
  char prefix[128];
  double rate;
  double run_for; /* < 0: the scenario's duration plus a short tail */
  const char *report;
  const char *scenario;
  double wait_match;
  bool loopback;
  bool verbose;
  bool echo;             /* --echo: peer_echo.c instead of the scenario */
  bool echo_best_effort; /* --echo-best-effort: the same readers, BEST_EFFORT */
  bool rogue;            /* --rogue: peer_rogue.c instead of the scenario */
  bool rate_set;         /* --rate given (--rogue's default is 200 Hz) */
} peer_options;

/* ---- scenario (peer_scenario.c) ---- */
typedef struct peer_master_out {
  bool publish;
  double p[3];
  double q[4];
  double gripper;
} peer_master_out;

typedef struct peer_pedals {
  bool operator_present, clutch, camera;
} peer_pedals;

#define PEER_MAX_EVENTS 32
typedef struct peer_scenario {
  int kind;
  const char *name;
  double duration;
  bool oneshot_done;
  bool gap_open;
  size_t n_events;
  double event_t[PEER_MAX_EVENTS];
  const char *event_name[PEER_MAX_EVENTS];
  peer_pedals last_pedals;
  bool have_pedals;
} peer_scenario;

/* Returns false for an unknown name. */
bool peer_scenario_init(peer_scenario *s, const char *name);
const char *peer_scenario_names(void);
/* Master samples and pedals at time t (s since start); logs events. */
void peer_scenario_step(peer_scenario *s, double t, peer_master_out out[PEER_ARMS],
                        peer_pedals *pedals);
extern const char *const peer_master_frame_ids[PEER_ARMS];

#endif
