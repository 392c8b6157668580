/* The peer's cycle at --rate: runs the script lines that are due, steps the
 * simulated joints, publishes rt/lowstate and the console's servo_cp (or,
 * with --echo-arm-sdk, the trivial bridge's samples). Time is the cycle's
 * nominal time since start; if the process falls more than 0.1 s behind it
 * skips cycles (counted) and the joints integrate over the longer step. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "g1_peer.h"

#include "geometry_msgs/msg/PoseStamped.h"

volatile sig_atomic_t g1_stop_requested = 0;

static void sleep_until(double t_mono) {
  struct timespec ts;
  ts.tv_sec = (time_t)floor(t_mono);
  ts.tv_nsec = (long)((t_mono - floor(t_mono)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR &&
         !g1_stop_requested) {
  }
}

/* Under the lock. */
static void script_sample(g1_peer *g, const g1_event *e, const char *error) {
  if (g->samples == NULL) return;
  fputs("{\"t\":", g->samples);
  g1_jnum(g->samples, g1_peer_time(g));
  fprintf(g->samples, ",\"topic\":\"script\",\"line_number\":%d,\"line\":%s", e->line, e->json);
  if (error != NULL) {
    fputs(",\"error\":", g->samples);
    g1_jstr(g->samples, error);
  }
  fputs("}\n", g->samples);
}

/* Under the lock. Returns true for "end". */
static bool execute(g1_peer *g, const g1_event *e, double t) {
  char error[160] = "";
  g1_arm_target *a = &g->arm[e->arm];
  const char *arm = g1_arm_names[e->arm];
  switch (e->action) {
    case ACT_POSE: g1_target_set(a, &e->pose); break;
    case ACT_ANCHOR:
      if (!g->have_measured[e->arm])
        snprintf(error, sizeof error, "anchor: no measured_cp received for %s yet", arm);
      else
        g1_target_set(a, &g->measured[e->arm]);
      break;
    case ACT_MOVE_BY:
    case ACT_MOVE_TO:
      if (!a->have) {
        snprintf(error, sizeof error, "%s: %s has no target yet (pose or anchor first)",
                 e->action == ACT_MOVE_BY ? "move_by" : "move_to", arm);
      } else {
        g1_target_eval(a, t);
        const g1_pose to =
            e->action == ACT_MOVE_TO ? e->pose : g1_pose_moved_by(&a->current, e->dp, e->rpy);
        g1_target_move(a, t, &to, e->duration);
      }
      break;
    case ACT_SERVO:
      a->stopped = e->value == SERVO_STOP;
      if (!a->stopped) a->record_next = true;
      break;
    case ACT_LOWSTATE:
      if (e->value == LOWSTATE_STOP || e->value == LOWSTATE_START)
        g->lowstate_on = e->value == LOWSTATE_START;
      else
        g->lowstate_bad_crc = e->value == LOWSTATE_BAD_CRC;
      break;
    case ACT_MODE_MACHINE: g->mode_machine = e->value; break;
    case ACT_END: break;
  }
  g->n.script_executed++;
  if (error[0] != '\0') g1_errors_add(&g->errors, e->line, t, error);
  script_sample(g, e, error[0] != '\0' ? error : NULL);
  return e->action == ACT_END;
}

static int publish_servo(g1_peer *g) {
  for (int arm = 0; arm < G1_ARMS; arm++) {
    pthread_mutex_lock(&g->lock);
    g1_arm_target *a = &g->arm[arm];
    const bool publish = a->have && !a->stopped;
    const g1_pose p = a->current;
    pthread_mutex_unlock(&g->lock);
    if (!publish) continue;
    geometry_msgs_msg_PoseStamped m;
    g1_fill_pose_msg(&m, &p, "base");
    if (g1_write(g, arm == G1_LEFT ? T_SERVO_L : T_SERVO_R, &m) != 0) return -1;
    pthread_mutex_lock(&g->lock);
    g->n.servo_cp_published[arm]++;
    const double t = g1_peer_time(g);
    /* At most 100 Hz per arm, and always the first after a change of target. */
    if (g->samples != NULL && (a->record_next || t - a->last_recorded_t >= 0.01)) {
      a->record_next = false;
      a->last_recorded_t = t;
      fputs("{\"t\":", g->samples);
      g1_jnum(g->samples, t);
      fputs(",\"topic\":\"servo_cp\",\"arm\":", g->samples);
      g1_jstr(g->samples, g1_arm_names[arm]);
      fputc(',', g->samples);
      g1_jpose(g->samples, &p);
      fputs(",\"stamp\":", g->samples);
      g1_jnum(g->samples, (double)m.header.stamp.sec + 1e-9 * (double)m.header.stamp.nanosec);
      fputs("}\n", g->samples);
    }
    pthread_mutex_unlock(&g->lock);
  }
  return 0;
}

static int dds_error(const g1_peer *g) {
  fprintf(stderr, "lapsurgie-g1-peer: DDS error: %s\n", g->dds.error);
  return 1;
}

int g1_run(g1_peer *g, const g1_script *s) {
  const double period = 1.0 / g->opt.rate;
  size_t next = 0;
  /* The first cycle is at the time the entities took to create; lines due
   * before it run then. */
  const double t_first = g1_peer_time(g);
  double prev_t = t_first, next_poll = 0.0;
  for (uint64_t k = 0; !g1_stop_requested; k++) {
    double t = t_first + (double)k * period;
    if (g->opt.duration >= 0 && t > g->opt.duration) break;
    sleep_until(g->t0 + t);
    const double behind = g1_now_monotonic() - (g->t0 + t);
    if (behind > period) g->n.late_cycles++;
    if (behind > 0.1) {
      const uint64_t skip = (uint64_t)floor(behind / period);
      g->n.skipped_cycles += skip;
      k += skip;
      t = t_first + (double)k * period;
    }
    bool end = false;
    pthread_mutex_lock(&g->lock);
    while (!end && next < s->n && s->v[next].t <= t + 1e-9) end = execute(g, &s->v[next++], t);
    if (!g->opt.echo) g1_robot_step(g, t - prev_t);
    for (int arm = 0; arm < G1_ARMS; arm++) g1_target_eval(&g->arm[arm], t);
    pthread_mutex_unlock(&g->lock);
    prev_t = t;

    int rc = g->opt.echo ? g1_echo_tick(g, t) : g1_robot_publish(g);
    if (rc == 0 && !g->opt.echo) rc = publish_servo(g);
    if (rc == 0 && t >= next_poll) {
      rc = g1_dds_poll_matches(&g->dds);
      next_poll = t + 0.1;
    }
    if (rc != 0) return dds_error(g);
    g->n.cycles++;
    g->ran_s = t;
    if (end) break;
  }
  return 0;
}
