/* JSON output helpers (samples and report), the list of script errors and
 * the clocks. Non-finite numbers are written as null. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "g1_peer.h"

const char *const g1_arm_names[G1_ARMS] = {"left", "right"};

void g1_jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
    switch (*p) {
      case '"': fputs("\\\"", f); break;
      case '\\': fputs("\\\\", f); break;
      case '\n': fputs("\\n", f); break;
      case '\r': fputs("\\r", f); break;
      case '\t': fputs("\\t", f); break;
      default:
        if (*p < 0x20)
          fprintf(f, "\\u%04x", *p);
        else
          fputc(*p, f);
    }
  }
  fputc('"', f);
}

void g1_jnum(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

void g1_jfloat(FILE *f, float v) {
  if (isfinite(v))
    fprintf(f, "%.9g", (double)v);
  else
    fputs("null", f);
}

void g1_jdoubles(FILE *f, const double *v, size_t n) {
  fputc('[', f);
  for (size_t i = 0; i < n; i++) {
    if (i) fputc(',', f);
    g1_jnum(f, v[i]);
  }
  fputc(']', f);
}

void g1_jpose(FILE *f, const g1_pose *p) {
  fputs("\"p\":", f);
  g1_jdoubles(f, p->p, 3);
  fputs(",\"q\":", f);
  g1_jdoubles(f, p->q, 4);
}

static void *xrealloc(void *p, size_t n) {
  void *r = realloc(p, n);
  if (r == NULL) {
    fputs("lapsurgie-g1-peer: out of memory\n", stderr);
    abort();
  }
  return r;
}

void g1_errors_add(g1_errors *e, int line, double t, const char *msg) {
  if (e->n == e->cap) {
    e->cap = e->cap ? 2 * e->cap : 16;
    e->line = xrealloc(e->line, e->cap * sizeof *e->line);
    e->t = xrealloc(e->t, e->cap * sizeof *e->t);
    e->msg = xrealloc(e->msg, e->cap * sizeof *e->msg);
  }
  e->line[e->n] = line;
  e->t[e->n] = t;
  e->msg[e->n] = strdup(msg);
  e->n++;
}

void g1_errors_free(g1_errors *e) {
  for (size_t i = 0; i < e->n; i++) free(e->msg[i]);
  free(e->line);
  free(e->t);
  free(e->msg);
  memset(e, 0, sizeof *e);
}

double g1_now_monotonic(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double g1_now_system(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double g1_peer_time(const g1_peer *g) { return g1_now_monotonic() - g->t0; }
