/* Reads and validates the script (JSON Lines, README "Script"): every line
 * is checked before the peer starts, so a bad script never half-runs.
 * Errors name the file and the line. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "g1_peer.h"

typedef struct ctx {
  const char *path;
  int line;
  char *err;
  size_t errlen;
} ctx;

static int fail(ctx *c, const char *fmt, ...) {
  int k = snprintf(c->err, c->errlen, "%s:%d: ", c->path, c->line);
  if (k < 0 || (size_t)k >= c->errlen) return -1;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->err + k, c->errlen - (size_t)k, fmt, ap);
  va_end(ap);
  return -1;
}

static const char *const known_keys[] = {"t",      "arm",   "pose",     "anchor",
                                         "move_by", "move_to", "duration", "servo",
                                         "lowstate", "mode_machine", "end", "initial_q"};
/* Keys that name what a line does; exactly one per timed line. */
static const char *const action_keys[] = {"pose",  "anchor",   "move_by",      "move_to",
                                          "servo", "lowstate", "mode_machine", "end"};
static const enum g1_action action_of[] = {ACT_POSE,  ACT_ANCHOR,   ACT_MOVE_BY,      ACT_MOVE_TO,
                                           ACT_SERVO, ACT_LOWSTATE, ACT_MODE_MACHINE, ACT_END};
#define N_ACTIONS (sizeof action_keys / sizeof action_keys[0])

static bool in_list(const char *k, const char *const *list, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(k, list[i]) == 0) return true;
  return false;
}

/* Unknown and duplicate keys are errors; `allowed` limits the known ones. */
static int check_keys(ctx *c, const cJSON *obj, const char *const *allowed, size_t n_allowed,
                      const char *what) {
  for (const cJSON *a = obj->child; a != NULL; a = a->next) {
    for (const cJSON *b = obj->child; b != a; b = b->next)
      if (strcmp(a->string, b->string) == 0) return fail(c, "duplicate key \"%s\"", a->string);
    if (!in_list(a->string, allowed, n_allowed)) {
      if (what == NULL || !in_list(a->string, known_keys, sizeof known_keys / sizeof known_keys[0]))
        return fail(c, "unknown key \"%s\"", a->string);
      return fail(c, "key \"%s\" does not go with \"%s\"", a->string, what);
    }
  }
  return 0;
}

static int numbers(ctx *c, const cJSON *arr, double *out, int n, const char *what) {
  if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != n)
    return fail(c, "\"%s\" must be an array of %d numbers", what, n);
  int i = 0;
  for (const cJSON *e = arr->child; e != NULL; e = e->next, i++) {
    if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
      return fail(c, "\"%s\"[%d] is not a finite number", what, i);
    out[i] = e->valuedouble;
  }
  return 0;
}

static int pose(ctx *c, const cJSON *v, const char *what, g1_pose *out) {
  static const char *const keys[] = {"p", "q"};
  if (!cJSON_IsObject(v)) return fail(c, "\"%s\" must be {\"p\":[x,y,z],\"q\":[x,y,z,w]}", what);
  if (check_keys(c, v, keys, 2, NULL) != 0) return -1;
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(v, "p");
  const cJSON *q = cJSON_GetObjectItemCaseSensitive(v, "q");
  if (p == NULL || q == NULL) return fail(c, "\"%s\" needs both \"p\" and \"q\"", what);
  if (numbers(c, p, out->p, 3, "p") != 0 || numbers(c, q, out->q, 4, "q") != 0) return -1;
  double nq = 0.0;
  for (int i = 0; i < 4; i++) nq += out->q[i] * out->q[i];
  nq = sqrt(nq);
  if (fabs(nq - 1.0) > 1e-3) return fail(c, "\"%s\".q is not a unit quaternion (|q| = %g)", what, nq);
  for (int i = 0; i < 4; i++) out->q[i] /= nq;
  return 0;
}

static int enum_value(ctx *c, const cJSON *v, const char *what, const char *const *names, int n,
                      int *out) {
  if (cJSON_IsString(v))
    for (int i = 0; i < n; i++)
      if (strcmp(v->valuestring, names[i]) == 0) {
        *out = i;
        return 0;
      }
  char list[128] = "";
  for (int i = 0; i < n; i++) {
    strncat(list, i ? "|" : "", sizeof list - strlen(list) - 1);
    strncat(list, names[i], sizeof list - strlen(list) - 1);
  }
  return fail(c, "\"%s\" must be one of %s", what, list);
}

static int timed_line(ctx *c, const cJSON *obj, double t_prev, g1_event *e) {
  const char *act = NULL;
  size_t k_act = 0;
  for (size_t k = 0; k < N_ACTIONS; k++) {
    if (cJSON_GetObjectItemCaseSensitive(obj, action_keys[k]) == NULL) continue;
    if (act != NULL) return fail(c, "\"%s\" and \"%s\" on one line", act, action_keys[k]);
    act = action_keys[k];
    k_act = k;
  }
  if (act == NULL && check_keys(c, obj, known_keys, sizeof known_keys / sizeof known_keys[0], NULL) != 0)
    return -1;
  if (act == NULL) return fail(c, "no action (pose, anchor, move_by, move_to, servo, lowstate, mode_machine, end)");
  e->action = action_of[k_act];
  const bool per_arm = e->action <= ACT_SERVO;
  const bool timed_move = e->action == ACT_MOVE_BY || e->action == ACT_MOVE_TO;
  const char *allowed[4] = {"t", act, per_arm ? "arm" : "t", timed_move ? "duration" : "t"};
  if (check_keys(c, obj, allowed, 4, act) != 0) return -1;

  const cJSON *t = cJSON_GetObjectItemCaseSensitive(obj, "t");
  if (!cJSON_IsNumber(t) || !isfinite(t->valuedouble) || t->valuedouble < 0)
    return fail(c, "\"t\" (seconds since start, >= 0) is missing or not a number");
  e->t = t->valuedouble;
  if (e->t < t_prev) return fail(c, "\"t\" %g is before the previous line's %g (lines sorted by t)", e->t, t_prev);

  if (per_arm) {
    static const char *const arms[] = {"left", "right"};
    const cJSON *arm = cJSON_GetObjectItemCaseSensitive(obj, "arm");
    if (arm == NULL) return fail(c, "\"%s\" needs \"arm\"", act);
    if (enum_value(c, arm, "arm", arms, 2, &e->arm) != 0) return -1;
  }
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, act);
  if (timed_move) {
    const cJSON *d = cJSON_GetObjectItemCaseSensitive(obj, "duration");
    e->duration = 0.0;
    if (d != NULL && (!cJSON_IsNumber(d) || !isfinite(d->valuedouble) || d->valuedouble < 0 ||
                      d->valuedouble > 3600))
      return fail(c, "\"duration\" must be a number of seconds in [0, 3600]");
    if (d != NULL) e->duration = d->valuedouble;
  }
  switch (e->action) {
    case ACT_POSE: return pose(c, v, "pose", &e->pose);
    case ACT_MOVE_TO: return pose(c, v, "move_to", &e->pose);
    case ACT_ANCHOR: {
      static const char *const anchors[] = {"measured"};
      return enum_value(c, v, "anchor", anchors, 1, &e->value);
    }
    case ACT_MOVE_BY: {
      static const char *const keys[] = {"p", "rpy"};
      if (!cJSON_IsObject(v) || v->child == NULL)
        return fail(c, "\"move_by\" must be {\"p\":[dx,dy,dz], \"rpy\":[r,p,y]} (either or both)");
      if (check_keys(c, v, keys, 2, NULL) != 0) return -1;
      const cJSON *p = cJSON_GetObjectItemCaseSensitive(v, "p");
      const cJSON *r = cJSON_GetObjectItemCaseSensitive(v, "rpy");
      if (p != NULL && numbers(c, p, e->dp, 3, "p") != 0) return -1;
      if (r != NULL && numbers(c, r, e->rpy, 3, "rpy") != 0) return -1;
      return 0;
    }
    case ACT_SERVO: {
      static const char *const servo[] = {"stop", "start"};
      return enum_value(c, v, "servo", servo, 2, &e->value);
    }
    case ACT_LOWSTATE: {
      static const char *const ls[] = {"stop", "start", "bad_crc", "good_crc"};
      return enum_value(c, v, "lowstate", ls, 4, &e->value);
    }
    case ACT_MODE_MACHINE:
      if (!cJSON_IsNumber(v) || v->valuedouble != floor(v->valuedouble) || v->valuedouble < 0 ||
          v->valuedouble > 255)
        return fail(c, "\"mode_machine\" must be an integer 0..255");
      e->value = (int)v->valuedouble;
      return 0;
    case ACT_END:
      if (!cJSON_IsTrue(v)) return fail(c, "\"end\" must be true");
      return 0;
  }
  return 0;
}

static bool blank(const char *s) {
  for (; *s; s++)
    if (*s != ' ' && *s != '\t' && *s != '\r' && *s != '\n') return false;
  return true;
}

int g1_script_load(const char *path, g1_script *s, char *err, size_t errlen) {
  memset(s, 0, sizeof *s);
  ctx c = {path, 0, err, errlen};
  FILE *f = fopen(path, "r");
  if (f == NULL) return fail(&c, "cannot open the script");
  char *buf = NULL;
  size_t cap = 0, n_cap = 0;
  int rc = 0;
  bool first = true;
  double t_prev = 0.0;
  while (rc == 0 && getline(&buf, &cap, f) >= 0) {
    c.line++;
    if (blank(buf)) continue;
    const char *end = NULL;
    cJSON *obj = cJSON_ParseWithOpts(buf, &end, 1);
    if (obj == NULL || !cJSON_IsObject(obj)) {
      rc = fail(&c, "not a JSON object");
      cJSON_Delete(obj);
      break;
    }
    if (cJSON_GetObjectItemCaseSensitive(obj, "initial_q") != NULL) {
      static const char *const keys[] = {"initial_q"};
      if (!first)
        rc = fail(&c, "\"initial_q\" only on the first line");
      else if (check_keys(&c, obj, keys, 1, "initial_q") == 0)
        rc = numbers(&c, cJSON_GetObjectItemCaseSensitive(obj, "initial_q"), s->initial_q,
                     G1_MOTORS, "initial_q");
      else
        rc = -1;
      s->have_initial = rc == 0;
    } else {
      if (s->n == n_cap) {
        n_cap = n_cap ? 2 * n_cap : 32;
        g1_event *v = realloc(s->v, n_cap * sizeof *v);
        if (v == NULL) {
          rc = fail(&c, "out of memory");
          cJSON_Delete(obj);
          break;
        }
        s->v = v;
      }
      g1_event *e = &s->v[s->n];
      memset(e, 0, sizeof *e);
      e->line = c.line;
      rc = timed_line(&c, obj, t_prev, e);
      if (rc == 0) {
        e->json = cJSON_PrintUnformatted(obj);
        t_prev = e->t;
        s->n++;
      }
    }
    first = false;
    cJSON_Delete(obj);
  }
  free(buf);
  if (rc == 0 && ferror(f)) rc = fail(&c, "read error");
  fclose(f);
  if (rc != 0) g1_script_free(s);
  return rc;
}

void g1_script_free(g1_script *s) {
  for (size_t i = 0; i < s->n; i++) cJSON_free(s->v[i].json);
  free(s->v);
  memset(s, 0, sizeof *s);
}
