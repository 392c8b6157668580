/* The G1's CRC, written here from docs/g1.md's description of Unitree's
 * crc32_core and nothing else (this is the independent implementation the
 * integration tests compare the bridge with): a bit loop over the 32-bit
 * words of the C struct as laid out in memory, padding included, every
 * word but the last (the crc itself). Padding must be zero, so every struct
 * handed in is memset to 0 before it is filled. */
#include <assert.h>
#include <string.h>

#include "g1_peer.h"
#include "unitree_hg/msg/LowCmd_.h"
#include "unitree_hg/msg/LowState_.h"

/* docs/g1.md: the sizes on x86-64 and aarch64 (natural alignment). */
static_assert(sizeof(unitree_hg_msg_dds__LowCmd_) == 1004, "LowCmd_ is 1004 bytes");
static_assert(sizeof(unitree_hg_msg_dds__LowState_) == 2092, "LowState_ is 2092 bytes");
static_assert(offsetof(unitree_hg_msg_dds__LowCmd_, crc) == 1000, "LowCmd_.crc is the last word");
static_assert(offsetof(unitree_hg_msg_dds__LowState_, crc) == 2088,
              "LowState_.crc is the last word");

#define CRC_POLY 0x04C11DB7u

uint32_t g1_crc32_core(const uint32_t *words, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; i++) {
    const uint32_t w = words[i];
    for (int b = 31; b >= 0; b--) {
      c = (c & 0x80000000u) ? (c << 1) ^ CRC_POLY : c << 1;
      if ((w >> b) & 1u) c ^= CRC_POLY;
    }
  }
  return c;
}

/* The words are read through a copy, so no type punning of the struct. */
static uint32_t crc_of(const void *msg, size_t size) {
  uint32_t words[2092 / 4];
  const size_t n = size / 4 - 1;
  memcpy(words, msg, n * 4);
  return g1_crc32_core(words, n);
}

uint32_t g1_lowcmd_crc(const unitree_hg_msg_dds__LowCmd_ *msg) { return crc_of(msg, sizeof *msg); }

uint32_t g1_lowstate_crc(const unitree_hg_msg_dds__LowState_ *msg) {
  return crc_of(msg, sizeof *msg);
}

/* Cyclone deserialises into memory whose padding bytes are whatever was
 * there: copy the fields, never the bytes. */
void g1_lowcmd_copy(unitree_hg_msg_dds__LowCmd_ *dst, const unitree_hg_msg_dds__LowCmd_ *src) {
  memset(dst, 0, sizeof *dst);
  dst->mode_pr = src->mode_pr;
  dst->mode_machine = src->mode_machine;
  for (int i = 0; i < G1_MOTORS; i++) {
    const unitree_hg_msg_dds__MotorCmd_ *s = &src->motor_cmd[i];
    unitree_hg_msg_dds__MotorCmd_ *d = &dst->motor_cmd[i];
    d->mode = s->mode;
    d->q = s->q;
    d->dq = s->dq;
    d->tau = s->tau;
    d->kp = s->kp;
    d->kd = s->kd;
    d->reserve = s->reserve;
  }
  for (int i = 0; i < 4; i++) dst->reserve[i] = src->reserve[i];
  dst->crc = src->crc;
}

void g1_lowstate_copy(unitree_hg_msg_dds__LowState_ *dst, const unitree_hg_msg_dds__LowState_ *src) {
  memset(dst, 0, sizeof *dst);
  dst->version[0] = src->version[0];
  dst->version[1] = src->version[1];
  dst->mode_pr = src->mode_pr;
  dst->mode_machine = src->mode_machine;
  dst->tick = src->tick;
  const unitree_hg_msg_dds__IMUState_ *si = &src->imu_state;
  unitree_hg_msg_dds__IMUState_ *di = &dst->imu_state;
  for (int i = 0; i < 4; i++) di->quaternion[i] = si->quaternion[i];
  for (int i = 0; i < 3; i++) {
    di->gyroscope[i] = si->gyroscope[i];
    di->accelerometer[i] = si->accelerometer[i];
    di->rpy[i] = si->rpy[i];
  }
  di->temperature = si->temperature;
  for (int m = 0; m < G1_MOTORS; m++) {
    const unitree_hg_msg_dds__MotorState_ *s = &src->motor_state[m];
    unitree_hg_msg_dds__MotorState_ *d = &dst->motor_state[m];
    d->mode = s->mode;
    d->q = s->q;
    d->dq = s->dq;
    d->ddq = s->ddq;
    d->tau_est = s->tau_est;
    d->temperature[0] = s->temperature[0];
    d->temperature[1] = s->temperature[1];
    d->vol = s->vol;
    d->sensor[0] = s->sensor[0];
    d->sensor[1] = s->sensor[1];
    d->motorstate = s->motorstate;
    for (int i = 0; i < 4; i++) d->reserve[i] = s->reserve[i];
  }
  for (int i = 0; i < 40; i++) dst->wireless_remote[i] = src->wireless_remote[i];
  for (int i = 0; i < 4; i++) dst->reserve[i] = src->reserve[i];
  dst->crc = src->crc;
}
