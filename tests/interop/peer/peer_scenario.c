/* The scripted masters: what MTML, MTMR and the pedals do at time t (seconds
 * since the console matched). Poses are in the master base frames, metres,
 * quaternions x, y, z, w. */
#include <math.h>
#include <string.h>

#include "peer.h"

enum { SC_DRIVE, SC_STALE, SC_BAD_QUATERNION, SC_NAN };

static const char *const names[] = {"drive", "stale", "bad_quaternion", "nan"};

const char *const peer_master_frame_ids[PEER_ARMS] = {"MTML_base", "MTMR_base"};

/* Timeline (s). */
#define T_ENGAGE_HOLD 1.5 /* still masters: the console engages itself */
#define T_MOVE_END 3.5    /* MTMR +40 mm along x, cosine ramp */
#define T_CLUTCH 4.5      /* clutch pressed, MTMR back -40 mm */
#define T_RELEASE 5.5     /* clutch released */
#define T_END 6.5
#define T_GAP 0.5 /* stale: MTML silent for this long */
#define MOVE_X 0.040
#define GRIPPER_RAD 0.3
#define YAW_RAD 0.05 /* identity-ish base rotations: +-0.05 rad about z */

static const double base_p[PEER_ARMS][3] = {{-0.030, 0.010, -0.020}, {0.030, 0.010, -0.020}};

bool peer_scenario_init(peer_scenario *s, const char *name) {
  memset(s, 0, sizeof *s);
  for (int k = 0; k < (int)(sizeof names / sizeof names[0]); k++) {
    if (strcmp(name, names[k]) == 0) {
      s->kind = k;
      s->name = names[k];
      s->duration = T_END;
      return true;
    }
  }
  return false;
}

const char *peer_scenario_names(void) { return "drive, stale, bad_quaternion, nan"; }

static void event(peer_scenario *s, double t, const char *name) {
  for (size_t i = 0; i < s->n_events; i++)
    if (s->event_name[i] == name) return; /* each event once */
  if (s->n_events == PEER_MAX_EVENTS) return;
  s->event_t[s->n_events] = t;
  s->event_name[s->n_events] = name;
  s->n_events++;
}

/* 0 → 1 over [t0, t1], smooth at both ends. */
static double ramp(double t, double t0, double t1) {
  if (t <= t0) return 0.0;
  if (t >= t1) return 1.0;
  const double pi = 3.14159265358979323846;
  return 0.5 * (1.0 - cos(pi * (t - t0) / (t1 - t0)));
}

static void still(int arm, peer_master_out *o) {
  double yaw = arm == PEER_LEFT ? YAW_RAD : -YAW_RAD;
  o->publish = true;
  memcpy(o->p, base_p[arm], sizeof o->p);
  o->q[0] = 0.0;
  o->q[1] = 0.0;
  o->q[2] = sin(0.5 * yaw);
  o->q[3] = cos(0.5 * yaw);
  o->gripper = GRIPPER_RAD;
}

void peer_scenario_step(peer_scenario *s, double t, peer_master_out out[PEER_ARMS],
                        peer_pedals *pedals) {
  still(PEER_LEFT, &out[PEER_LEFT]);
  still(PEER_RIGHT, &out[PEER_RIGHT]);

  /* MTMR: out 40 mm while engaged, back 40 mm while clutched. */
  double dx = MOVE_X * (ramp(t, T_ENGAGE_HOLD, T_MOVE_END) - ramp(t, T_CLUTCH, T_RELEASE));
  out[PEER_RIGHT].p[0] += dx;
  if (t >= T_ENGAGE_HOLD) event(s, t, "move_start");
  if (t >= T_MOVE_END) event(s, t, "move_end");
  if (t >= T_RELEASE) event(s, t, "move_back_end");

  pedals->operator_present = true;
  pedals->clutch = t >= T_CLUTCH && t < T_RELEASE;
  pedals->camera = false;

  if (t >= T_ENGAGE_HOLD) {
    switch (s->kind) {
      case SC_STALE:
        if (t < T_ENGAGE_HOLD + T_GAP) {
          out[PEER_LEFT].publish = false;
          if (!s->gap_open) event(s, t, "mtml_stopped");
          s->gap_open = true;
        } else if (s->gap_open) {
          event(s, t, "mtml_resumed");
          s->gap_open = false;
        }
        break;
      case SC_BAD_QUATERNION:
        if (!s->oneshot_done) {
          out[PEER_LEFT].q[0] = 0.0;
          out[PEER_LEFT].q[1] = 0.0;
          out[PEER_LEFT].q[2] = 0.0;
          out[PEER_LEFT].q[3] = 2.0;
          s->oneshot_done = true;
          event(s, t, "mtml_bad_quaternion_sample");
        }
        break;
      case SC_NAN:
        if (!s->oneshot_done) {
          out[PEER_RIGHT].p[0] = NAN;
          s->oneshot_done = true;
          event(s, t, "mtmr_nan_sample");
        }
        break;
      default:
        break;
    }
  }

  if (!s->have_pedals || pedals->operator_present != s->last_pedals.operator_present)
    event(s, t, pedals->operator_present ? "operator_present_pressed" : "operator_present_released");
  if (s->have_pedals && pedals->clutch != s->last_pedals.clutch)
    event(s, t, pedals->clutch ? "clutch_pressed" : "clutch_released");
  s->last_pedals = *pedals;
  s->have_pedals = true;
  if (t >= T_END) event(s, t, "scenario_end");
}
