/* Reader callbacks (Cyclone's receive threads). Each takes everything
 * available and, under the peer's lock, updates the state and appends its
 * samples lines. The G1 role reads rt/arm_sdk and the console's topics;
 * --echo-arm-sdk reads rt/lowstate and servo_cp instead. */
#include <math.h>
#include <string.h>

#include "g1_peer.h"

#include "crtk_msgs/msg/OperatingState.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "sensor_msgs/msg/JointState.h"
#include "unitree_hg/msg/LowCmd_.h"
#include "unitree_hg/msg/LowState_.h"

#define TAKE_MAX 32

/* Calls `each` for every valid sample; the loan goes back after each batch. */
static void take_all(dds_entity_t reader, g1_peer *g, int id,
                     void (*each)(g1_peer *g, int id, const void *sample, double t)) {
  void *samples[TAKE_MAX];
  dds_sample_info_t infos[TAKE_MAX];
  for (;;) {
    samples[0] = NULL;
    dds_return_t n = dds_take(reader, samples, infos, TAKE_MAX, TAKE_MAX);
    if (n <= 0) break;
    pthread_mutex_lock(&g->lock);
    const double t = g1_peer_time(g);
    for (dds_return_t i = 0; i < n && !g->closing; i++)
      if (infos[i].valid_data) each(g, id, samples[i], t);
    pthread_mutex_unlock(&g->lock);
    dds_return_loan(reader, samples, n);
  }
}

static int arm_of(int id) {
  return (id == T_SERVO_L || id == T_MCP_L || id == T_MJS_L) ? G1_LEFT : G1_RIGHT;
}

static void begin(g1_peer *g, double t, const char *topic) {
  fputs("{\"t\":", g->samples);
  g1_jnum(g->samples, t);
  if (topic != NULL) {
    fputs(",\"topic\":", g->samples);
    g1_jstr(g->samples, topic);
  }
}

/* ---- the G1 role ---- */

static bool lowcmd_finite(const unitree_hg_msg_dds__LowCmd_ *m) {
  for (int i = 0; i < G1_MOTORS; i++) {
    const unitree_hg_msg_dds__MotorCmd_ *c = &m->motor_cmd[i];
    if (!isfinite(c->q) || !isfinite(c->dq) || !isfinite(c->tau) || !isfinite(c->kp) ||
        !isfinite(c->kd))
      return false;
  }
  return true;
}

#define MOTOR_FIELD(name, expr)                        \
  do {                                                 \
    fputs(",\"" name "\":[", f);                       \
    for (int i = 0; i < G1_MOTORS; i++) {              \
      if (i) fputc(',', f);                            \
      const unitree_hg_msg_dds__MotorCmd_ *c = &m->motor_cmd[i]; \
      expr;                                            \
    }                                                  \
    fputc(']', f);                                     \
  } while (0)

static void record_arm_sdk(g1_peer *g, double t, const unitree_hg_msg_dds__LowCmd_ *m,
                           uint32_t expected, bool applied) {
  FILE *f = g->samples;
  if (f == NULL) return;
  begin(g, t, "arm_sdk");
  fprintf(f, ",\"crc_ok\":%s,\"crc\":%u,\"crc_expected\":%u,\"applied\":%s,\"mode_pr\":%u",
          m->crc == expected ? "true" : "false", m->crc, expected, applied ? "true" : "false",
          m->mode_pr);
  fprintf(f, ",\"mode_machine\":%u,\"weight\":", m->mode_machine);
  g1_jfloat(f, m->motor_cmd[G1_WEIGHT_SLOT].q);
  MOTOR_FIELD("q", g1_jfloat(f, c->q));
  MOTOR_FIELD("dq", g1_jfloat(f, c->dq));
  MOTOR_FIELD("kp", g1_jfloat(f, c->kp));
  MOTOR_FIELD("kd", g1_jfloat(f, c->kd));
  MOTOR_FIELD("tau", g1_jfloat(f, c->tau));
  MOTOR_FIELD("mode", fprintf(f, "%u", c->mode));
  fputs(",\"measured\":", f);
  g1_jdoubles(f, &g->q[G1_UPPER_FIRST], G1_UPPER_COUNT);
  fputs("}\n", f);
}

static void each_arm_sdk(g1_peer *g, int id, const void *sample, double t) {
  (void)id;
  unitree_hg_msg_dds__LowCmd_ m;
  g1_lowcmd_copy(&m, sample); /* zero padding, then the CRC of our own struct */
  const uint32_t expected = g1_lowcmd_crc(&m);
  const bool crc_ok = expected == m.crc;
  g->n.arm_sdk_received++;
  bool applied = false;
  if (!crc_ok) {
    g->n.arm_sdk_crc_bad++; /* ignored, as the robot drops it */
  } else {
    g->n.arm_sdk_crc_ok++;
    if (!lowcmd_finite(&m)) {
      g->n.arm_sdk_nonfinite++;
    } else {
      double w = m.motor_cmd[G1_WEIGHT_SLOT].q;
      w = w < 0 ? 0 : (w > 1 ? 1 : w);
      g->weight = w;
      for (int i = G1_UPPER_FIRST; i <= G1_UPPER_LAST; i++)
        g->target[i] = m.motor_cmd[i].mode == 1
                           ? w * (double)m.motor_cmd[i].q + (1.0 - w) * g->q_own[i]
                           : g->q_own[i];
      applied = true;
    }
  }
  record_arm_sdk(g, t, &m, expected, applied);
}

void g1_on_arm_sdk(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_arm_sdk);
}

static void pose_of(const geometry_msgs_msg_PoseStamped *m, g1_pose *p) {
  p->p[0] = m->pose.position.x;
  p->p[1] = m->pose.position.y;
  p->p[2] = m->pose.position.z;
  p->q[0] = m->pose.orientation.x;
  p->q[1] = m->pose.orientation.y;
  p->q[2] = m->pose.orientation.z;
  p->q[3] = m->pose.orientation.w;
}

static void each_measured_cp(g1_peer *g, int id, const void *sample, double t) {
  const geometry_msgs_msg_PoseStamped *m = sample;
  const int arm = arm_of(id);
  g->n.measured_cp_received[arm]++;
  pose_of(m, &g->measured[arm]);
  g->have_measured[arm] = true;
  if (g->samples == NULL) return;
  begin(g, t, "measured_cp");
  fputs(",\"arm\":", g->samples);
  g1_jstr(g->samples, g1_arm_names[arm]);
  fputc(',', g->samples);
  g1_jpose(g->samples, &g->measured[arm]);
  fputs(",\"frame_id\":", g->samples);
  g1_jstr(g->samples, m->header.frame_id);
  fputs(",\"stamp\":", g->samples);
  g1_jnum(g->samples, (double)m->header.stamp.sec + 1e-9 * (double)m->header.stamp.nanosec);
  fputs("}\n", g->samples);
}

void g1_on_measured_cp(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_measured_cp);
}

static void each_measured_js(g1_peer *g, int id, const void *sample, double t) {
  const sensor_msgs_msg_JointState *m = sample;
  const int arm = arm_of(id);
  const bool first = g->n.measured_js_received[arm] == 0;
  g->n.measured_js_received[arm]++;
  /* At most 50 Hz per arm in the samples. */
  if (g->samples == NULL || (!first && t - g->last_js_recorded[arm] < 0.02)) return;
  g->last_js_recorded[arm] = t;
  FILE *f = g->samples;
  begin(g, t, "measured_js");
  fputs(",\"arm\":", f);
  g1_jstr(f, g1_arm_names[arm]);
  fputs(",\"name\":[", f);
  for (uint32_t i = 0; i < m->name._length; i++) {
    if (i) fputc(',', f);
    g1_jstr(f, m->name._buffer[i]);
  }
  fputs("],\"position\":", f);
  g1_jdoubles(f, m->position._buffer, m->position._length);
  fputs("}\n", f);
}

void g1_on_measured_js(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_measured_js);
}

static void each_operating_state(g1_peer *g, int id, const void *sample, double t) {
  (void)id;
  const crtk_msgs_msg_OperatingState *m = sample;
  g->n.operating_state_received++;
  if (g->samples == NULL) return;
  begin(g, t, "operating_state");
  fputs(",\"state\":", g->samples);
  g1_jstr(g->samples, m->state);
  fprintf(g->samples, ",\"is_homed\":%s,\"is_busy\":%s}\n", m->is_homed ? "true" : "false",
          m->is_busy ? "true" : "false");
}

void g1_on_operating_state(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_operating_state);
}

/* ---- --echo-arm-sdk: a trivial bridge's readers ---- */

static void each_lowstate(g1_peer *g, int id, const void *sample, double t) {
  (void)id;
  unitree_hg_msg_dds__LowState_ m;
  g1_lowstate_copy(&m, sample);
  g->n.lowstate_received++;
  if (g1_lowstate_crc(&m) != m.crc) {
    g->n.lowstate_crc_bad++;
    return;
  }
  g->n.lowstate_crc_ok++;
  for (int i = 0; i < G1_MOTORS; i++) g->echo_q_meas[i] = m.motor_state[i].q;
  g->echo_mode_machine = m.mode_machine;
  if (!g->echo_have_state) {
    /* The takeover posture: held from the first valid state on. */
    memcpy(g->echo_q_hold, g->echo_q_meas, sizeof g->echo_q_hold);
    g->echo_have_state = true;
    g->echo_start_t = t;
  }
}

void g1_on_lowstate(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_lowstate);
}

static void each_servo_cp(g1_peer *g, int id, const void *sample, double t) {
  (void)t;
  const int arm = arm_of(id);
  g->n.servo_cp_received[arm]++;
  pose_of(sample, &g->echo_servo[arm]);
  g->echo_have_servo[arm] = true;
  g->echo_servo_new[arm] = true;
}

void g1_on_servo_cp(dds_entity_t reader, void *arg) {
  g1_endpoint *e = arg;
  take_all(reader, e->peer, e->id, each_servo_cp);
}
