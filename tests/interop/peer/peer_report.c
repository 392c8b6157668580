/* Writes the report as one JSON document. Non-finite numbers become null. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "peer_report.h"

#include "dds/version.h"

static void jstr(FILE *f, const char *s) {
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

static void jnum(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.17g", v);
  else
    fputs("null", f);
}

static void jnames(FILE *f, const name_set *s) {
  fputc('[', f);
  for (size_t i = 0; i < s->n; i++) {
    if (i) fputs(", ", f);
    jstr(f, s->v[i]);
  }
  fputc(']', f);
}

static void jvec3(FILE *f, bool have, const double v[3]) {
  if (!have) {
    fputs("null", f);
    return;
  }
  fputc('[', f);
  for (int i = 0; i < 3; i++) {
    if (i) fputs(", ", f);
    jnum(f, v[i]);
  }
  fputc(']', f);
}

static bool names_all(const name_set *s, const char *expected) {
  if (s->n == 0 || s->overflow) return false;
  for (size_t i = 0; i < s->n; i++)
    if (strcmp(s->v[i], expected) != 0) return false;
  return true;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Nearest-rank percentile of a sorted list. */
static double percentile(const double *v, size_t n, double p) {
  size_t rank = (size_t)ceil(p * (double)n);
  if (rank < 1) rank = 1;
  return v[rank - 1];
}

static void jlatency(FILE *f, const double_list *l) {
  if (l->n == 0) {
    fputs("null", f);
    return;
  }
  double *v = malloc(l->n * sizeof *v);
  if (v == NULL) {
    fputs("null", f);
    return;
  }
  memcpy(v, l->v, l->n * sizeof *v);
  qsort(v, l->n, sizeof *v, cmp_double);
  fputs("{\"count\": ", f);
  fprintf(f, "%zu", l->n);
  fputs(", \"p50\": ", f);
  jnum(f, percentile(v, l->n, 0.50));
  fputs(", \"p99\": ", f);
  jnum(f, percentile(v, l->n, 0.99));
  fputs(", \"max\": ", f);
  jnum(f, v[l->n - 1]);
  fputc('}', f);
  free(v);
}

static void jpose(FILE *f, const peer_dds *dds, int r, const pose_stats *s, bool servo) {
  fputs("{\"topic\": ", f);
  jstr(f, dds->reader_topic[r]);
  fprintf(f, ", \"received\": %llu", (unsigned long long)s->received);
  fputs(", \"matched_writers\": ", f);
  fprintf(f, "%u", dds->matched_writers[r]);
  fputs(", \"writer_type_names\": ", f);
  jnames(f, &dds->writer_types[r]);
  fputs(", \"type_name_ok\": ", f);
  fputs(names_all(&dds->writer_types[r], dds->reader_type[r]) ? "true" : "false", f);
  fputs(", \"frame_ids\": ", f);
  jnames(f, &s->frame_ids);
  fprintf(f, ", \"valid_pose\": %llu", (unsigned long long)s->valid_pose);
  fprintf(f, ", \"stamp_matched\": %llu", (unsigned long long)s->stamp_matched);
  if (servo) {
    fputs(", \"latency_s\": ", f);
    jlatency(f, &s->latency);
  }
  fputs(", \"first_position\": ", f);
  jvec3(f, s->have_first, s->first);
  fputs(", \"last_position\": ", f);
  jvec3(f, s->have_first, s->last);
  fputs(", \"max_displacement_m\": ", f);
  if (s->have_first)
    jnum(f, s->max_displacement);
  else
    fputs("null", f);
  fputc('}', f);
}

int peer_write_report(const char *path, const peer_options *opt, const peer_scenario *sc,
                      const peer_dds *dds, peer_record *rec, const peer_run_info *run) {
  FILE *f = fopen(path, "w");
  if (f == NULL) return -1;
  pthread_mutex_lock(&rec->lock);

  fputs("{\n  \"peer\": ", f);
  jstr(f, run->version_line);
  fputs(",\n  \"dds\": {\"implementation\": \"Eclipse Cyclone DDS\", \"version\": ", f);
  jstr(f, DDS_VERSION);
  fputs(", \"type_information\": false, \"data_representation\": \"XCDR1\"}", f);
  fputs(",\n  \"options\": {\"domain\": ", f);
  fprintf(f, "%u, \"prefix\": ", opt->domain);
  jstr(f, opt->prefix);
  fputs(", \"rate_hz\": ", f);
  jnum(f, opt->rate);
  fputs(", \"run_for_s\": ", f);
  jnum(f, run->run_for_s);
  fputs(", \"wait_match_s\": ", f);
  jnum(f, opt->wait_match);
  fprintf(f, ", \"loopback\": %s}", opt->loopback ? "true" : "false");

  fputs(",\n  \"match\": {\"console_matched\": ", f);
  fputs(run->matched ? "true" : "false", f);
  fputs(", \"waited_s\": ", f);
  jnum(f, run->waited_s);
  fputc('}', f);

  fputs(",\n  \"scenario\": {\"name\": ", f);
  jstr(f, sc->name);
  fputs(", \"duration_s\": ", f);
  jnum(f, sc->duration);
  fputs(", \"start_system_time\": ", f);
  jnum(f, run->start_system);
  fputs(", \"ran_s\": ", f);
  jnum(f, run->ran_s);
  fprintf(f, ", \"cycles\": %llu, \"late_cycles\": %llu, \"events\": [",
          (unsigned long long)run->cycles, (unsigned long long)run->late_cycles);
  for (size_t i = 0; i < sc->n_events; i++) {
    fputs(i ? ", " : "", f);
    fputs("{\"t\": ", f);
    jnum(f, sc->event_t[i]);
    fputs(", \"event\": ", f);
    jstr(f, sc->event_name[i]);
    fputc('}', f);
  }
  fputs("]}", f);

  fputs(",\n  \"sent\": {", f);
  for (int w = 0; w < W_COUNT; w++) {
    fputs(w ? ",\n    " : "\n    ", f);
    jstr(f, dds->writer_topic[w]);
    fputs(": {\"type_name\": ", f);
    jstr(f, dds->writer_type[w]);
    fprintf(f, ", \"samples\": %llu, \"matched_readers\": %u, \"reader_type_names\": ",
            (unsigned long long)dds->written[w], dds->matched_readers[w]);
    jnames(f, &dds->reader_types[w]);
    fputs(", \"type_name_ok\": ", f);
    fputs(names_all(&dds->reader_types[w], dds->writer_type[w]) ? "true" : "false", f);
    if (w <= W_MTMR_CP) {
      fputs(", \"frame_id\": ", f);
      jstr(f, peer_master_frame_ids[w - W_MTML_CP]);
    }
    fputc('}', f);
  }
  fputs("\n  }", f);

  fputs(",\n  \"arms\": {", f);
  for (int a = 0; a < PEER_ARMS; a++) {
    fputs(a ? ",\n    " : "\n    ", f);
    jstr(f, peer_arm_names[a]);
    fputs(": {\"master\": ", f);
    jstr(f, peer_master_names[a]);
    fprintf(f, ", \"master_stamps_sent\": %zu", rec->sent[a].n);
    fputs(",\n      \"servo_cp\": ", f);
    jpose(f, dds, a == PEER_LEFT ? R_LEFT_SERVO : R_RIGHT_SERVO, &rec->servo[a], true);
    fputs(",\n      \"tool_setpoint_cp\": ", f);
    jpose(f, dds, a == PEER_LEFT ? R_LEFT_SETPOINT : R_RIGHT_SETPOINT, &rec->setpoint[a], false);
    fputc('}', f);
  }
  fputs("\n  }", f);

  const state_stats *s = &rec->state;
  fputs(",\n  \"console_state\": {\"topic\": ", f);
  jstr(f, dds->reader_topic[R_STATE]);
  fprintf(f, ", \"received\": %llu, \"matched_writers\": %u, \"writer_type_names\": ",
          (unsigned long long)s->received, dds->matched_writers[R_STATE]);
  jnames(f, &dds->writer_types[R_STATE]);
  fputs(", \"type_name_ok\": ", f);
  fputs(names_all(&dds->writer_types[R_STATE], PEER_TYPE_STATE) ? "true" : "false", f);
  fputs(", \"arm_states_seen\": ", f);
  jnames(f, &s->states_all);
  fputs(", \"arm_states_by_arm\": {\"left\": ", f);
  jnames(f, &s->states_by_arm[PEER_LEFT]);
  fputs(", \"right\": ", f);
  jnames(f, &s->states_by_arm[PEER_RIGHT]);
  fputs("}, \"robot_states_seen\": ", f);
  jnames(f, &s->robot_states);
  fputs(", \"last_status_text\": ", f);
  if (s->last_status_text)
    jstr(f, s->last_status_text);
  else
    fputs("null", f);
  fputs("}\n}\n", f);

  pthread_mutex_unlock(&rec->lock);
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}
