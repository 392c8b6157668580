/* --echo-arm-sdk: the other end of the wire, for the peer's self-test. A
 * trivial bridge: once rt/lowstate is valid it holds the first measured q
 * (plus --echo-offset on motors 12..28) on rt/arm_sdk with the weight
 * ramping 0 -> 1 over --echo-ramp and a valid CRC, except every
 * --echo-bad-every-th sample, which has a wrong CRC and a q 0.5 rad away
 * (so a robot that applied it would show it). On the console domain it
 * answers each servo_cp with the same pose as measured_cp, the arm's
 * measured q as measured_js, and an ENABLED operating_state at 10 Hz. */
#include <string.h>

#include "g1_peer.h"

#include "crtk_msgs/msg/OperatingState.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "sensor_msgs/msg/JointState.h"
#include "unitree_hg/msg/LowCmd_.h"

#define ECHO_BAD_Q_OFFSET 0.5
#define ECHO_KP 60.0f /* docs/g1.md: the SDK example's gains */
#define ECHO_KD 1.5f

static const char *const joint_suffix[G1_ARM_JOINTS] = {
    "shoulder_pitch_joint", "shoulder_roll_joint", "shoulder_yaw_joint", "elbow_joint",
    "wrist_roll_joint",     "wrist_pitch_joint",   "wrist_yaw_joint"};

static int publish_arm_sdk(g1_peer *g, double t) {
  pthread_mutex_lock(&g->lock);
  const bool have = g->echo_have_state;
  double hold[G1_MOTORS];
  memcpy(hold, g->echo_q_hold, sizeof hold);
  const int mode_machine = g->echo_mode_machine;
  const double since = t - g->echo_start_t;
  const uint64_t seq = g->n.arm_sdk_published + 1;
  pthread_mutex_unlock(&g->lock);
  if (!have) return 0; /* takeover only once lowstate is valid */

  double w = g->opt.echo_ramp > 0 ? since / g->opt.echo_ramp : 1.0;
  w = w < 0 ? 0 : (w > 1 ? 1 : w);
  const bool bad = g->opt.echo_bad_every > 0 && seq % (uint64_t)g->opt.echo_bad_every == 0;
  unitree_hg_msg_dds__LowCmd_ m;
  memset(&m, 0, sizeof m); /* zero padding: it is part of the CRC */
  m.mode_pr = 0;
  m.mode_machine = (uint8_t)mode_machine;
  for (int i = G1_UPPER_FIRST; i <= G1_UPPER_LAST; i++) {
    unitree_hg_msg_dds__MotorCmd_ *c = &m.motor_cmd[i];
    c->mode = 1;
    c->q = (float)(hold[i] + g->opt.echo_offset + (bad ? ECHO_BAD_Q_OFFSET : 0.0));
    c->kp = ECHO_KP;
    c->kd = ECHO_KD;
  }
  m.motor_cmd[G1_WEIGHT_SLOT].q = (float)w;
  m.crc = g1_lowcmd_crc(&m);
  if (bad) m.crc ^= 0x1u;
  if (g1_write(g, T_ARM_SDK, &m) != 0) return -1;
  pthread_mutex_lock(&g->lock);
  g->n.arm_sdk_published++;
  if (bad) g->n.arm_sdk_bad_crc_published++;
  pthread_mutex_unlock(&g->lock);
  return 0;
}

static int answer_arm(g1_peer *g, int arm) {
  pthread_mutex_lock(&g->lock);
  const bool fresh = g->echo_servo_new[arm];
  g->echo_servo_new[arm] = false;
  const g1_pose p = g->echo_servo[arm];
  double q[G1_ARM_JOINTS];
  memcpy(q, &g->echo_q_meas[arm == G1_LEFT ? G1_LEFT_FIRST : G1_RIGHT_FIRST], sizeof q);
  pthread_mutex_unlock(&g->lock);
  if (!fresh) return 0;

  geometry_msgs_msg_PoseStamped cp;
  g1_fill_pose_msg(&cp, &p, "base");
  if (g1_write(g, arm == G1_LEFT ? T_MCP_L : T_MCP_R, &cp) != 0) return -1;

  char names[G1_ARM_JOINTS][48];
  char *name_ptrs[G1_ARM_JOINTS];
  for (int j = 0; j < G1_ARM_JOINTS; j++) {
    snprintf(names[j], sizeof names[j], "%s_%s", g1_arm_names[arm], joint_suffix[j]);
    name_ptrs[j] = names[j];
  }
  sensor_msgs_msg_JointState js;
  memset(&js, 0, sizeof js);
  js.header.stamp = cp.header.stamp;
  js.header.frame_id = "";
  js.name._length = js.name._maximum = G1_ARM_JOINTS;
  js.name._buffer = name_ptrs;
  js.position._length = js.position._maximum = G1_ARM_JOINTS;
  js.position._buffer = q;
  if (g1_write(g, arm == G1_LEFT ? T_MJS_L : T_MJS_R, &js) != 0) return -1;

  pthread_mutex_lock(&g->lock);
  g->n.measured_cp_published[arm]++;
  g->n.measured_js_published[arm]++;
  pthread_mutex_unlock(&g->lock);
  return 0;
}

int g1_echo_tick(g1_peer *g, double t) {
  static double next_state = 0.0;
  if (publish_arm_sdk(g, t) != 0) return -1;
  for (int arm = 0; arm < G1_ARMS; arm++)
    if (answer_arm(g, arm) != 0) return -1;
  if (t >= next_state) {
    next_state = t + 0.1;
    crtk_msgs_msg_OperatingState s;
    memset(&s, 0, sizeof s);
    geometry_msgs_msg_PoseStamped stamp_source;
    const g1_pose identity = {{0, 0, 0}, {0, 0, 0, 1}};
    g1_fill_pose_msg(&stamp_source, &identity, "");
    s.header = stamp_source.header;
    s.state = "ENABLED";
    s.is_homed = true;
    s.is_busy = false;
    if (g1_write(g, T_OPSTATE, &s) != 0) return -1;
    pthread_mutex_lock(&g->lock);
    g->n.operating_state_published++;
    pthread_mutex_unlock(&g->lock);
  }
  return 0;
}
