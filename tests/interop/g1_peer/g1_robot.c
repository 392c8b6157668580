/* The simulated G1 at the joint level: every motor starts at the script's
 * initial_q, which is also the robot's own hold posture; motors 12..28 move
 * towards the target the last valid arm_sdk sample set (g1_listen.c) with a
 * first-order lag; rt/lowstate carries them with Unitree's CRC. */
#include <string.h>

#include "g1_peer.h"

#include "unitree_hg/msg/LowState_.h"

void g1_robot_init(g1_peer *g, const g1_script *s) {
  for (int i = 0; i < G1_MOTORS; i++) {
    g->q[i] = s->have_initial ? s->initial_q[i] : 0.0;
    g->q_own[i] = g->q[i];
    g->target[i] = g->q[i];
    g->dq[i] = 0.0;
  }
  g->weight = 0.0;
  g->mode_machine = g->opt.mode_machine;
  g->tick = 0;
  g->lowstate_on = true;
  g->lowstate_bad_crc = false;
}

void g1_robot_step(g1_peer *g, double dt) {
  if (dt <= 0) return;
  double k = dt / g->opt.tau;
  if (k > 1.0) k = 1.0;
  for (int i = G1_UPPER_FIRST; i <= G1_UPPER_LAST; i++) {
    const double before = g->q[i];
    g->q[i] += (g->target[i] - g->q[i]) * k;
    g->dq[i] = (g->q[i] - before) / dt;
  }
}

int g1_robot_publish(g1_peer *g) {
  unitree_hg_msg_dds__LowState_ m;
  memset(&m, 0, sizeof m); /* zero padding: it is part of the CRC */
  pthread_mutex_lock(&g->lock);
  if (!g->lowstate_on) {
    pthread_mutex_unlock(&g->lock);
    return 0;
  }
  g->tick++;
  m.version[0] = 1;
  m.version[1] = 0;
  m.mode_pr = 0;
  m.mode_machine = (uint8_t)g->mode_machine;
  m.tick = g->tick;
  m.imu_state.quaternion[0] = 1.0f; /* w, x, y, z: upright */
  m.imu_state.accelerometer[2] = 9.81f;
  m.imu_state.temperature = 30;
  for (int i = 0; i < G1_MOTORS; i++) {
    unitree_hg_msg_dds__MotorState_ *s = &m.motor_state[i];
    s->mode = 1;
    s->q = (float)g->q[i];
    s->dq = (float)g->dq[i];
    s->temperature[0] = 30;
    s->temperature[1] = 30;
    s->vol = 48.0f;
  }
  const bool bad = g->lowstate_bad_crc;
  pthread_mutex_unlock(&g->lock);

  m.crc = g1_lowstate_crc(&m);
  if (bad) m.crc ^= 0x1u;
  if (g1_write(g, T_LOWSTATE, &m) != 0) return -1;
  pthread_mutex_lock(&g->lock);
  g->n.lowstate_published++;
  if (bad) g->n.lowstate_bad_crc_published++;
  pthread_mutex_unlock(&g->lock);
  return 0;
}
