/* What the peer sent and received, shared between the main loop (writer)
 * and Cyclone's listener threads (readers), under one mutex. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "peer.h"

const char *const peer_arm_names[PEER_ARMS] = {"left", "right"};
const char *const peer_master_names[PEER_ARMS] = {"MTML", "MTMR"};

static void *xrealloc(void *p, size_t size) {
  void *q = realloc(p, size);
  if (q == NULL) {
    fputs("lapsurgie-cyclone-peer: out of memory\n", stderr);
    abort();
  }
  return q;
}

void name_set_add(name_set *s, const char *name) {
  if (name == NULL) name = "";
  for (size_t i = 0; i < s->n; i++)
    if (strcmp(s->v[i], name) == 0) return;
  if (s->n == PEER_MAX_NAMES) {
    s->overflow = true;
    return;
  }
  size_t len = strlen(name) + 1;
  s->v[s->n] = xrealloc(NULL, len);
  memcpy(s->v[s->n], name, len);
  s->n++;
}

void name_set_clear(name_set *s) {
  for (size_t i = 0; i < s->n; i++) free(s->v[i]);
  s->n = 0;
  s->overflow = false;
}

static void pose_stats_fini(pose_stats *s) {
  name_set_clear(&s->frame_ids);
  free(s->latency.v);
  memset(s, 0, sizeof *s);
}

void peer_record_init(peer_record *r) {
  memset(r, 0, sizeof *r);
  pthread_mutex_init(&r->lock, NULL);
}

void peer_record_fini(peer_record *r) {
  for (int a = 0; a < PEER_ARMS; a++) {
    free(r->sent[a].v);
    pose_stats_fini(&r->servo[a]);
    pose_stats_fini(&r->setpoint[a]);
    name_set_clear(&r->state.states_by_arm[a]);
  }
  name_set_clear(&r->state.states_all);
  name_set_clear(&r->state.robot_states);
  free(r->state.last_status_text);
  pthread_mutex_destroy(&r->lock);
}

static int stamp_cmp(peer_stamp a, peer_stamp b) {
  if (a.sec != b.sec) return a.sec < b.sec ? -1 : 1;
  if (a.nanosec != b.nanosec) return a.nanosec < b.nanosec ? -1 : 1;
  return 0;
}

void peer_record_sent(peer_record *r, int arm, peer_stamp stamp) {
  pthread_mutex_lock(&r->lock);
  stamp_list *l = &r->sent[arm];
  if (l->n == l->cap) {
    l->cap = l->cap ? 2 * l->cap : 4096;
    l->v = xrealloc(l->v, l->cap * sizeof *l->v);
  }
  /* The system clock normally runs forward: append, else insert in order. */
  size_t i = l->n;
  while (i > 0 && stamp_cmp(l->v[i - 1], stamp) > 0) {
    l->v[i] = l->v[i - 1];
    i--;
  }
  l->v[i] = stamp;
  l->n++;
  pthread_mutex_unlock(&r->lock);
}

static bool stamp_known(const stamp_list *l, peer_stamp s) {
  size_t lo = 0, hi = l->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    int c = stamp_cmp(l->v[mid], s);
    if (c == 0) return true;
    if (c < 0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return false;
}

static void double_list_push(double_list *l, double v) {
  if (l->n == l->cap) {
    l->cap = l->cap ? 2 * l->cap : 4096;
    l->v = xrealloc(l->v, l->cap * sizeof *l->v);
  }
  l->v[l->n++] = v;
}

void peer_record_pose(peer_record *r, pose_stats *s, int arm, peer_stamp stamp,
                      const char *frame_id, const double p[3], const double q[4],
                      double now, bool match_stamps) {
  bool finite = true;
  for (int i = 0; i < 3; i++) finite = finite && isfinite(p[i]);
  double qq = 0.0;
  for (int i = 0; i < 4; i++) {
    finite = finite && isfinite(q[i]);
    qq += q[i] * q[i];
  }
  bool unit = finite && fabs(sqrt(qq) - 1.0) < 1e-6;

  pthread_mutex_lock(&r->lock);
  s->received++;
  if (unit) s->valid_pose++;
  name_set_add(&s->frame_ids, frame_id);
  if (match_stamps && stamp_known(&r->sent[arm], stamp)) {
    s->stamp_matched++;
    double_list_push(&s->latency, now - peer_stamp_seconds(stamp));
  }
  bool p_finite = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
  if (p_finite) {
    if (!s->have_first) {
      memcpy(s->first, p, sizeof s->first);
      s->have_first = true;
    }
    double d2 = 0.0;
    for (int i = 0; i < 3; i++) d2 += (p[i] - s->first[i]) * (p[i] - s->first[i]);
    if (sqrt(d2) > s->max_displacement) s->max_displacement = sqrt(d2);
    memcpy(s->last, p, sizeof s->last);
  }
  pthread_mutex_unlock(&r->lock);
}

double peer_stamp_seconds(peer_stamp s) { return (double)s.sec + 1e-9 * (double)s.nanosec; }

peer_stamp peer_now_stamp(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  peer_stamp s = {(int32_t)ts.tv_sec, (uint32_t)ts.tv_nsec};
  return s;
}

double peer_now_system(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double peer_now_monotonic(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
