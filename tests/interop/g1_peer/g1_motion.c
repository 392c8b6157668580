/* The console side's targets: set, moved smoothly (cosine profile on the
 * position, slerp on the rotation) and evaluated each cycle. Quaternions
 * x, y, z, w; rotations compose in the base frame (left multiplication). */
#include <math.h>
#include <string.h>

#include "g1_peer.h"

static const double pi = 3.14159265358979323846;

static void quat_mul(const double a[4], const double b[4], double out[4]) {
  const double ax = a[0], ay = a[1], az = a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  out[0] = aw * bx + ax * bw + ay * bz - az * by;
  out[1] = aw * by - ax * bz + ay * bw + az * bx;
  out[2] = aw * bz + ax * by - ay * bx + az * bw;
  out[3] = aw * bw - ax * bx - ay * by - az * bz;
}

static void quat_normalise(double q[4]) {
  const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] /= n;
}

/* ROS convention: R = Rz(yaw) Ry(pitch) Rx(roll). */
static void quat_from_rpy(const double rpy[3], double q[4]) {
  const double cr = cos(rpy[0] / 2), sr = sin(rpy[0] / 2);
  const double cp = cos(rpy[1] / 2), sp = sin(rpy[1] / 2);
  const double cy = cos(rpy[2] / 2), sy = sin(rpy[2] / 2);
  q[0] = sr * cp * cy - cr * sp * sy;
  q[1] = cr * sp * cy + sr * cp * sy;
  q[2] = cr * cp * sy - sr * sp * cy;
  q[3] = cr * cp * cy + sr * sp * sy;
}

/* Shortest-path slerp, f in [0, 1]. */
static void quat_slerp(const double a[4], const double b_in[4], double f, double out[4]) {
  double b[4];
  double d = 0.0;
  for (int i = 0; i < 4; i++) d += a[i] * b_in[i];
  const double sign = d < 0 ? -1.0 : 1.0;
  for (int i = 0; i < 4; i++) b[i] = sign * b_in[i];
  d = fabs(d);
  if (d > 1.0 - 1e-12) {
    for (int i = 0; i < 4; i++) out[i] = a[i] + f * (b[i] - a[i]);
  } else {
    const double th = acos(d);
    const double wa = sin((1 - f) * th) / sin(th), wb = sin(f * th) / sin(th);
    for (int i = 0; i < 4; i++) out[i] = wa * a[i] + wb * b[i];
  }
  quat_normalise(out);
}

g1_pose g1_pose_moved_by(const g1_pose *from, const double dp[3], const double rpy[3]) {
  g1_pose out;
  for (int i = 0; i < 3; i++) out.p[i] = from->p[i] + dp[i];
  double r[4];
  quat_from_rpy(rpy, r);
  quat_mul(r, from->q, out.q);
  quat_normalise(out.q);
  return out;
}

void g1_target_set(g1_arm_target *a, const g1_pose *p) {
  a->have = true;
  a->moving = false;
  a->current = *p;
  a->record_next = true;
}

void g1_target_move(g1_arm_target *a, double t, const g1_pose *to, double duration) {
  g1_target_eval(a, t); /* from the value it has now, even mid-move */
  a->from = a->current;
  a->to = *to;
  a->t0 = t;
  a->duration = duration;
  a->moving = duration > 0;
  if (!a->moving) a->current = *to;
  a->record_next = true;
}

void g1_target_eval(g1_arm_target *a, double t) {
  if (!a->have || !a->moving) return;
  double s = (t - a->t0) / a->duration;
  if (s >= 1.0) {
    a->current = a->to;
    a->moving = false;
    return;
  }
  if (s < 0.0) s = 0.0;
  const double f = 0.5 * (1.0 - cos(pi * s)); /* zero velocity at both ends */
  for (int i = 0; i < 3; i++) a->current.p[i] = a->from.p[i] + f * (a->to.p[i] - a->from.p[i]);
  quat_slerp(a->from.q, a->to.q, f, a->current.q);
}
