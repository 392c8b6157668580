/* lapsurgie-g1-peer: an independent DDS peer (Eclipse Cyclone DDS 0.10, C
 * API, idlc types) that plays a Unitree G1 at the joint level on one domain
 * and the console on another, for the integration tests of
 * lapsurgie-g1-bridge. Shared declarations; tests/interop/README.md has the
 * options, the script and the samples. */
#ifndef LAPSURGIE_G1_PEER_H
#define LAPSURGIE_G1_PEER_H

#include <pthread.h>
#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dds/dds.h"

/* docs/g1.md: 35 motor slots; 12..14 waist, 15..21 left arm, 22..28 right
 * arm; motor_cmd[29].q is the arm_sdk weight. */
#define G1_MOTORS 35
#define G1_UPPER_FIRST 12
#define G1_UPPER_LAST 28
#define G1_UPPER_COUNT (G1_UPPER_LAST - G1_UPPER_FIRST + 1)
#define G1_WEIGHT_SLOT 29
#define G1_ARM_JOINTS 7
#define G1_LEFT_FIRST 15
#define G1_RIGHT_FIRST 22

#define G1_TYPE_LOWSTATE "unitree_hg::msg::dds_::LowState_"
#define G1_TYPE_LOWCMD "unitree_hg::msg::dds_::LowCmd_"
#define G1_TYPE_POSE "geometry_msgs::msg::dds_::PoseStamped_"
#define G1_TYPE_JOINT "sensor_msgs::msg::dds_::JointState_"
#define G1_TYPE_OPSTATE "crtk_msgs::msg::dds_::OperatingState_"

enum { G1_LEFT = 0, G1_RIGHT = 1, G1_ARMS = 2 };
extern const char *const g1_arm_names[G1_ARMS];

/* ---- options (g1_main.c) ---- */
typedef struct g1_options {
  uint32_t robot_domain, console_domain;
  const char *script, *samples, *report;
  double rate;     /* Hz */
  double tau;      /* s, first-order lag of the simulated joints */
  double duration; /* s; < 0: until the script's end or a signal */
  int mode_machine;
  char prefix[128];
  bool loopback;
  /* --echo-arm-sdk: the other end of the wire, a trivial bridge */
  bool echo;
  double echo_ramp;   /* s, weight 0 -> 1 */
  double echo_offset; /* rad added to the held q of motors 12..28 */
  int echo_bad_every; /* every Nth arm_sdk sample has a wrong CRC; 0: never */
} g1_options;

/* ---- poses and targets (g1_motion.c); quaternions x, y, z, w ---- */
typedef struct g1_pose {
  double p[3];
  double q[4];
} g1_pose;

typedef struct g1_arm_target {
  bool have, stopped, moving;
  g1_pose current;
  double t0, duration;
  g1_pose from, to;
  bool record_next;       /* record the next servo_cp published */
  double last_recorded_t; /* decimation of the servo_cp samples */
} g1_arm_target;

void g1_target_set(g1_arm_target *a, const g1_pose *p);
void g1_target_move(g1_arm_target *a, double t, const g1_pose *to, double duration);
void g1_target_eval(g1_arm_target *a, double t);
/* from moved by dp (base frame) and rotated by the base-frame rpy increment. */
g1_pose g1_pose_moved_by(const g1_pose *from, const double dp[3], const double rpy[3]);

/* ---- script (g1_script.c) ---- */
enum g1_action {
  ACT_POSE,
  ACT_ANCHOR,
  ACT_MOVE_BY,
  ACT_MOVE_TO,
  ACT_SERVO,
  ACT_LOWSTATE,
  ACT_MODE_MACHINE,
  ACT_END
};
enum { LOWSTATE_STOP, LOWSTATE_START, LOWSTATE_BAD_CRC, LOWSTATE_GOOD_CRC };
enum { SERVO_STOP, SERVO_START };

typedef struct g1_event {
  int line;
  double t;
  enum g1_action action;
  int arm;
  g1_pose pose; /* pose, move_to */
  double dp[3], rpy[3];
  double duration;
  int value; /* servo, lowstate, mode_machine */
  char *json; /* the line as read, re-serialised */
} g1_event;

typedef struct g1_script {
  g1_event *v;
  size_t n;
  bool have_initial;
  double initial_q[G1_MOTORS];
} g1_script;

/* 0, or -1 with "FILE:LINE: reason" in err. */
int g1_script_load(const char *path, g1_script *s, char *err, size_t errlen);
void g1_script_free(g1_script *s);

/* ---- JSON output and the samples file (g1_json.c) ---- */
void g1_jstr(FILE *f, const char *s);
void g1_jnum(FILE *f, double v);   /* %.17g, null if not finite */
void g1_jfloat(FILE *f, float v);  /* %.9g: a float's exact decimal round trip */
void g1_jdoubles(FILE *f, const double *v, size_t n);
void g1_jpose(FILE *f, const g1_pose *p); /* "p": [..], "q": [..] */

typedef struct g1_errors {
  size_t n, cap;
  int *line;
  double *t;
  char **msg;
} g1_errors;
void g1_errors_add(g1_errors *e, int line, double t, const char *msg);
void g1_errors_free(g1_errors *e);

/* ---- CRC (g1_crc.c): Unitree's crc32_core over the idlc C structs ---- */
struct unitree_hg_msg_dds__LowCmd_;
struct unitree_hg_msg_dds__LowState_;
uint32_t g1_crc32_core(const uint32_t *words, size_t n);
/* msg must have zero padding (memset before filling). */
uint32_t g1_lowcmd_crc(const struct unitree_hg_msg_dds__LowCmd_ *msg);
uint32_t g1_lowstate_crc(const struct unitree_hg_msg_dds__LowState_ *msg);
/* Copies a received sample field by field into a zeroed struct. */
void g1_lowcmd_copy(struct unitree_hg_msg_dds__LowCmd_ *dst,
                    const struct unitree_hg_msg_dds__LowCmd_ *src);
void g1_lowstate_copy(struct unitree_hg_msg_dds__LowState_ *dst,
                      const struct unitree_hg_msg_dds__LowState_ *src);

/* ---- DDS entities (g1_dds.c) ---- */
enum {
  T_LOWSTATE,
  T_ARM_SDK,
  T_SERVO_L,
  T_SERVO_R,
  T_MCP_L,
  T_MCP_R,
  T_MJS_L,
  T_MJS_R,
  T_OPSTATE,
  T_COUNT
};
#define G1_TOPIC_MAX 160
#define G1_MAX_NAMES 4

struct g1_peer;
typedef struct g1_endpoint {
  struct g1_peer *peer;
  int id;
  char topic[G1_TOPIC_MAX];
  const char *type_name;
  bool writer;
  dds_entity_t entity;
  uint32_t matched, max_matched;
  size_t n_remote_types;
  char *remote_types[G1_MAX_NAMES]; /* type names of the matched remote ends */
  bool remote_types_overflow;
} g1_endpoint;

typedef struct g1_dds {
  dds_entity_t domain[2], participant[2]; /* [0] robot, [1] console */
  g1_endpoint ep[T_COUNT];
  char error[256];
} g1_dds;

/* ---- counters ---- */
typedef struct g1_counts {
  uint64_t cycles, late_cycles, skipped_cycles;
  uint64_t lowstate_published, lowstate_bad_crc_published;
  uint64_t arm_sdk_received, arm_sdk_crc_ok, arm_sdk_crc_bad, arm_sdk_nonfinite;
  uint64_t servo_cp_published[G1_ARMS];
  uint64_t measured_cp_received[G1_ARMS], measured_js_received[G1_ARMS];
  uint64_t operating_state_received;
  uint64_t script_executed;
  /* --echo-arm-sdk */
  uint64_t lowstate_received, lowstate_crc_ok, lowstate_crc_bad;
  uint64_t arm_sdk_published, arm_sdk_bad_crc_published;
  uint64_t servo_cp_received[G1_ARMS], measured_cp_published[G1_ARMS];
  uint64_t measured_js_published[G1_ARMS], operating_state_published;
} g1_counts;

/* ---- the whole peer; `lock` guards everything a listener touches ---- */
typedef struct g1_peer {
  g1_options opt;
  pthread_mutex_t lock;
  double t0; /* CLOCK_MONOTONIC at start */
  FILE *samples;
  bool samples_failed;
  bool closing; /* set at the end: listeners drop what still arrives */
  /* robot role */
  double q[G1_MOTORS], dq[G1_MOTORS], q_own[G1_MOTORS], target[G1_MOTORS];
  double weight;
  int mode_machine;
  uint32_t tick;
  bool lowstate_on, lowstate_bad_crc;
  /* console role */
  g1_arm_target arm[G1_ARMS];
  bool have_measured[G1_ARMS];
  g1_pose measured[G1_ARMS];
  double last_js_recorded[G1_ARMS];
  /* echo role */
  bool echo_have_state;
  double echo_q_hold[G1_MOTORS], echo_q_meas[G1_MOTORS];
  int echo_mode_machine;
  double echo_start_t;
  bool echo_have_servo[G1_ARMS], echo_servo_new[G1_ARMS];
  g1_pose echo_servo[G1_ARMS];
  g1_counts n;
  g1_errors errors;
  g1_dds dds;
  double ran_s;
} g1_peer;

double g1_now_monotonic(void);
double g1_now_system(void);
double g1_peer_time(const g1_peer *g); /* s since start */

/* g1_dds.c */
int g1_dds_open(g1_peer *g);
void g1_dds_close(g1_dds *dds);
int g1_dds_poll_matches(g1_dds *dds);
int g1_write(g1_peer *g, int id, const void *msg);
void g1_fill_pose_msg(void *pose_stamped, const g1_pose *p, const char *frame_id);

/* g1_listen.c: the reader callbacks, per role */
void g1_on_arm_sdk(dds_entity_t reader, void *arg);
void g1_on_measured_cp(dds_entity_t reader, void *arg);
void g1_on_measured_js(dds_entity_t reader, void *arg);
void g1_on_operating_state(dds_entity_t reader, void *arg);
void g1_on_lowstate(dds_entity_t reader, void *arg);
void g1_on_servo_cp(dds_entity_t reader, void *arg);

/* g1_robot.c: the simulated joints and rt/lowstate */
void g1_robot_init(g1_peer *g, const g1_script *s);
void g1_robot_step(g1_peer *g, double dt); /* under lock */
int g1_robot_publish(g1_peer *g);

/* g1_loop.c */
extern volatile sig_atomic_t g1_stop_requested;
int g1_run(g1_peer *g, const g1_script *s);

/* g1_echo.c: --echo-arm-sdk's publishers, one tick */
int g1_echo_tick(g1_peer *g, double t);

/* g1_report.c */
int g1_write_report(g1_peer *g, const char *version_line);

#endif
