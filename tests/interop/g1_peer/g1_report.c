/* Writes the report (README "Report") as one JSON document. */
#include <string.h>

#include "g1_peer.h"

#include "dds/version.h"
#include "unitree_hg/msg/LowCmd_.h"
#include "unitree_hg/msg/LowState_.h"

static void per_arm(FILE *f, const char *key, const uint64_t v[G1_ARMS], bool last) {
  fprintf(f, "    \"%s\": {\"left\": %llu, \"right\": %llu}%s\n", key, (unsigned long long)v[0],
          (unsigned long long)v[1], last ? "" : ",");
}

static void count(FILE *f, const char *key, uint64_t v) {
  fprintf(f, "    \"%s\": %llu,\n", key, (unsigned long long)v);
}

static bool types_ok(const g1_endpoint *e) {
  if (e->n_remote_types == 0 || e->remote_types_overflow) return false;
  for (size_t k = 0; k < e->n_remote_types; k++)
    if (strcmp(e->remote_types[k], e->type_name) != 0) return false;
  return true;
}

static void endpoints(FILE *f, const g1_dds *dds) {
  fputs("  \"endpoints\": {", f);
  for (int i = 0; i < T_COUNT; i++) {
    const g1_endpoint *e = &dds->ep[i];
    fputs(i ? ",\n    " : "\n    ", f);
    g1_jstr(f, e->topic);
    fputs(": {\"kind\": ", f);
    g1_jstr(f, e->writer ? "writer" : "reader");
    fputs(", \"domain\": ", f);
    g1_jstr(f, (i == T_LOWSTATE || i == T_ARM_SDK) ? "robot" : "console");
    fputs(", \"type_name\": ", f);
    g1_jstr(f, e->type_name);
    fprintf(f, ", \"matched\": %u, \"max_matched\": %u, \"remote_type_names\": [", e->matched,
            e->max_matched);
    for (size_t k = 0; k < e->n_remote_types; k++) {
      if (k) fputs(", ", f);
      g1_jstr(f, e->remote_types[k]);
    }
    fprintf(f, "], \"type_name_ok\": %s}", types_ok(e) ? "true" : "false");
  }
  fputs("\n  },\n", f);
}

static void counts(FILE *f, const g1_counts *n, bool echo) {
  fputs("  \"counts\": {\n", f);
  count(f, "cycles", n->cycles);
  count(f, "late_cycles", n->late_cycles);
  count(f, "skipped_cycles", n->skipped_cycles);
  count(f, "script_lines_executed", n->script_executed);
  if (!echo) {
    count(f, "lowstate_published", n->lowstate_published);
    count(f, "lowstate_bad_crc_published", n->lowstate_bad_crc_published);
    count(f, "arm_sdk_received", n->arm_sdk_received);
    count(f, "arm_sdk_crc_ok", n->arm_sdk_crc_ok);
    count(f, "arm_sdk_crc_bad", n->arm_sdk_crc_bad);
    count(f, "arm_sdk_nonfinite", n->arm_sdk_nonfinite);
    count(f, "operating_state_received", n->operating_state_received);
    per_arm(f, "servo_cp_published", n->servo_cp_published, false);
    per_arm(f, "measured_cp_received", n->measured_cp_received, false);
    per_arm(f, "measured_js_received", n->measured_js_received, true);
  } else {
    count(f, "lowstate_received", n->lowstate_received);
    count(f, "lowstate_crc_ok", n->lowstate_crc_ok);
    count(f, "lowstate_crc_bad", n->lowstate_crc_bad);
    count(f, "arm_sdk_published", n->arm_sdk_published);
    count(f, "arm_sdk_bad_crc_published", n->arm_sdk_bad_crc_published);
    count(f, "operating_state_published", n->operating_state_published);
    per_arm(f, "servo_cp_received", n->servo_cp_received, false);
    per_arm(f, "measured_cp_published", n->measured_cp_published, false);
    per_arm(f, "measured_js_published", n->measured_js_published, true);
  }
  fputs("  },\n", f);
}

int g1_write_report(g1_peer *g, const char *version_line) {
  if (g->opt.report == NULL) return 0;
  FILE *f = fopen(g->opt.report, "w");
  if (f == NULL) return -1;
  const g1_options *o = &g->opt;
  pthread_mutex_lock(&g->lock);
  fputs("{\n  \"peer\": ", f);
  g1_jstr(f, version_line);
  fputs(",\n  \"dds\": {\"implementation\": \"Eclipse Cyclone DDS\", \"version\": ", f);
  g1_jstr(f, DDS_VERSION);
  fputs(", \"type_information\": false, \"data_representation\": \"XCDR1\"},\n", f);
  fprintf(f, "  \"role\": \"%s\",\n", o->echo ? "echo_arm_sdk" : "g1");
  fprintf(f, "  \"options\": {\"robot_domain\": %u, \"console_domain\": %u, \"arm_prefix\": ",
          o->robot_domain, o->console_domain);
  g1_jstr(f, o->prefix);
  fputs(", \"rate_hz\": ", f);
  g1_jnum(f, o->rate);
  fputs(", \"tau_s\": ", f);
  g1_jnum(f, o->tau);
  fprintf(f, ", \"mode_machine\": %d, \"duration_s\": ", o->mode_machine);
  if (o->duration >= 0)
    g1_jnum(f, o->duration);
  else
    fputs("null", f);
  fprintf(f, ", \"loopback\": %s, \"echo_arm_sdk\": %s", o->loopback ? "true" : "false",
          o->echo ? "true" : "false");
  if (o->echo) {
    fputs(", \"echo_ramp_s\": ", f);
    g1_jnum(f, o->echo_ramp);
    fputs(", \"echo_offset_rad\": ", f);
    g1_jnum(f, o->echo_offset);
    fprintf(f, ", \"echo_bad_every\": %d", o->echo_bad_every);
  }
  fputs("},\n", f);
  fprintf(f,
          "  \"types\": {\"lowstate\": \"%s\", \"arm_sdk\": \"%s\", \"servo_cp\": \"%s\","
          " \"measured_cp\": \"%s\", \"measured_js\": \"%s\", \"operating_state\": \"%s\"},\n",
          G1_TYPE_LOWSTATE, G1_TYPE_LOWCMD, G1_TYPE_POSE, G1_TYPE_POSE, G1_TYPE_JOINT,
          G1_TYPE_OPSTATE);
  fprintf(f, "  \"sizes\": {\"LowCmd_\": %zu, \"LowState_\": %zu},\n",
          sizeof(unitree_hg_msg_dds__LowCmd_), sizeof(unitree_hg_msg_dds__LowState_));
  fputs("  \"ran_s\": ", f);
  g1_jnum(f, g->ran_s);
  fputs(",\n", f);
  counts(f, &g->n, o->echo);
  endpoints(f, &g->dds);
  if (!o->echo) {
    fputs("  \"last\": {\"weight\": ", f);
    g1_jnum(f, g->weight);
    fprintf(f, ", \"mode_machine\": %d, \"tick\": %u, \"measured\": ", g->mode_machine, g->tick);
    g1_jdoubles(f, &g->q[G1_UPPER_FIRST], G1_UPPER_COUNT);
    fputs("},\n", f);
  }
  fputs("  \"errors\": [", f);
  for (size_t i = 0; i < g->errors.n; i++) {
    fprintf(f, "%s{\"line\": %d, \"t\": ", i ? ", " : "", g->errors.line[i]);
    g1_jnum(f, g->errors.t[i]);
    fputs(", \"error\": ", f);
    g1_jstr(f, g->errors.msg[i]);
    fputc('}', f);
  }
  fprintf(f, "],\n  \"samples_ok\": %s\n}\n", g->samples_failed ? "false" : "true");
  pthread_mutex_unlock(&g->lock);
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}
