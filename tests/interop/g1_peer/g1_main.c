/* lapsurgie-g1-peer: plays a Unitree G1 at the joint level (rt/lowstate,
 * rt/arm_sdk) on --robot-domain and the console (servo_cp out; measured_cp,
 * measured_js, operating_state in) on --console-domain, following a script,
 * recording every sample. See tests/interop/README.md. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dds/version.h"
#include "g1_peer.h"

#ifndef LAPSURGIE_PEER_VERSION
#define LAPSURGIE_PEER_VERSION "0"
#endif
static const char version_line[] =
    "lapsurgie-g1-peer " LAPSURGIE_PEER_VERSION " (Eclipse Cyclone DDS " DDS_VERSION ")";

static void on_signal(int sig) {
  (void)sig;
  g1_stop_requested = 1;
}

static void usage(FILE *f) {
  fputs("usage: lapsurgie-g1-peer --robot-domain R --console-domain C [options]\n"
        "  --robot-domain R     DDS domain of rt/lowstate and rt/arm_sdk (0-232)\n"
        "  --console-domain C   DDS domain of the console's topics (0-232, not R)\n"
        "  --script FILE        JSON Lines script (default: none)\n"
        "  --samples FILE       JSON Lines record of every sample (default: none)\n"
        "  --report FILE        JSON report written at exit (default: none)\n"
        "  --rate HZ            cycle rate: lowstate and servo_cp (10-2000, default 500)\n"
        "  --mode-machine N     published mode_machine (0-255, default 5)\n"
        "  --tau S              joint lag time constant (0.001-10, default 0.02)\n"
        "  --duration S         stop after S seconds (default: script end or signal)\n"
        "  --loopback           Cyclone on 127.0.0.1 only, unicast discovery\n"
        "  --arm-prefix /P      console topic prefix (default /lapsurgie)\n"
        "  --echo-arm-sdk       play a trivial bridge instead (self-test): lowstate in,\n"
        "                       arm_sdk out; servo_cp in, measured_cp/js and state out\n"
        "  --echo-ramp S        echo: weight 0 -> 1 over S seconds (0-60, default 1)\n"
        "  --echo-offset RAD    echo: added to the held q of motors 12-28 (-1..1, default 0)\n"
        "  --echo-bad-every N   echo: every Nth arm_sdk has a wrong CRC (0: never, default 50)\n"
        "  --version, --help\n",
        f);
}

static int usage_error(const char *fmt, const char *arg) {
  fputs("lapsurgie-g1-peer: ", stderr);
  fprintf(stderr, fmt, arg);
  fputc('\n', stderr);
  usage(stderr);
  return 2;
}

static bool parse_double(const char *s, double lo, double hi, double *out) {
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !isfinite(v) || v < lo || v > hi) return false;
  *out = v;
  return true;
}

static bool parse_int(const char *s, double lo, double hi, int *out) {
  double d = 0;
  if (!parse_double(s, lo, hi, &d) || d != floor(d)) return false;
  *out = (int)d;
  return true;
}

/* 0: run; 1: done (help/version printed); 2: usage error. */
static int parse_args(int argc, char **argv, g1_options *o) {
  memset(o, 0, sizeof *o);
  snprintf(o->prefix, sizeof o->prefix, "/lapsurgie");
  o->rate = 500.0;
  o->tau = 0.02;
  o->duration = -1.0;
  o->mode_machine = 5;
  o->echo_ramp = 1.0;
  o->echo_bad_every = 50;
  int robot = -1, console = -1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 1;
    }
    if (strcmp(a, "--version") == 0) {
      puts(version_line);
      return 1;
    }
    if (strcmp(a, "--loopback") == 0) {
      o->loopback = true;
      continue;
    }
    if (strcmp(a, "--echo-arm-sdk") == 0) {
      o->echo = true;
      continue;
    }
    static const char *const valued[] = {
        "--robot-domain", "--console-domain", "--script",     "--samples",   "--report",
        "--rate",         "--mode-machine",   "--tau",        "--duration",  "--arm-prefix",
        "--echo-ramp",    "--echo-offset",    "--echo-bad-every"};
    bool known = false;
    for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++)
      known = known || strcmp(a, valued[k]) == 0;
    if (!known) return usage_error("unknown option %s", a);
    if (i + 1 >= argc) return usage_error("%s needs a value", a);
    const char *v = argv[++i];
    bool ok = true;
    if (strcmp(a, "--robot-domain") == 0) {
      ok = parse_int(v, 0, 232, &robot);
    } else if (strcmp(a, "--console-domain") == 0) {
      ok = parse_int(v, 0, 232, &console);
    } else if (strcmp(a, "--script") == 0) {
      ok = *v != '\0';
      o->script = v;
    } else if (strcmp(a, "--samples") == 0) {
      ok = *v != '\0';
      o->samples = v;
    } else if (strcmp(a, "--report") == 0) {
      ok = *v != '\0';
      o->report = v;
    } else if (strcmp(a, "--rate") == 0) {
      ok = parse_double(v, 10, 2000, &o->rate);
    } else if (strcmp(a, "--mode-machine") == 0) {
      ok = parse_int(v, 0, 255, &o->mode_machine);
    } else if (strcmp(a, "--tau") == 0) {
      ok = parse_double(v, 0.001, 10, &o->tau);
    } else if (strcmp(a, "--duration") == 0) {
      ok = parse_double(v, 0.001, 86400, &o->duration);
    } else if (strcmp(a, "--arm-prefix") == 0) {
      size_t n = strlen(v);
      ok = n >= 2 && v[0] == '/' && v[n - 1] != '/' && n < sizeof o->prefix;
      if (ok) snprintf(o->prefix, sizeof o->prefix, "%s", v);
    } else if (strcmp(a, "--echo-ramp") == 0) {
      ok = parse_double(v, 0, 60, &o->echo_ramp);
    } else if (strcmp(a, "--echo-offset") == 0) {
      ok = parse_double(v, -1, 1, &o->echo_offset);
    } else {
      ok = parse_int(v, 0, 1000000, &o->echo_bad_every);
    }
    if (!ok) {
      fprintf(stderr, "lapsurgie-g1-peer: bad %s %s (see --help)\n", a, v);
      return 2;
    }
  }
  if (robot < 0 || console < 0) return usage_error("%s", "--robot-domain and --console-domain are required");
  if (robot == console) return usage_error("%s", "--robot-domain and --console-domain must differ");
  o->robot_domain = (uint32_t)robot;
  o->console_domain = (uint32_t)console;
  return 0;
}

/* The trivial bridge has no console role to script: only "end". */
static int check_echo_script(const g1_options *o, const g1_script *s) {
  if (!o->echo) return 0;
  if (s->have_initial) {
    fprintf(stderr, "lapsurgie-g1-peer: %s:1: initial_q has no meaning with --echo-arm-sdk\n",
            o->script);
    return 2;
  }
  for (size_t i = 0; i < s->n; i++)
    if (s->v[i].action != ACT_END) {
      fprintf(stderr, "lapsurgie-g1-peer: %s:%d: only \"end\" lines with --echo-arm-sdk\n",
              o->script, s->v[i].line);
      return 2;
    }
  return 0;
}

int main(int argc, char **argv) {
  static g1_peer g; /* large: static storage */
  int pa = parse_args(argc, argv, &g.opt);
  if (pa == 1) return 0;
  if (pa != 0) return 2;

  g1_script script;
  memset(&script, 0, sizeof script);
  if (g.opt.script != NULL) {
    char err[512];
    if (g1_script_load(g.opt.script, &script, err, sizeof err) != 0) {
      fprintf(stderr, "lapsurgie-g1-peer: bad script: %s\n", err);
      return 2;
    }
  }
  if (check_echo_script(&g.opt, &script) != 0) {
    g1_script_free(&script);
    return 2;
  }
  /* Unwritable outputs fail now, not after the run. */
  if (g.opt.report != NULL) {
    FILE *f = fopen(g.opt.report, "w");
    if (f == NULL) {
      fprintf(stderr, "lapsurgie-g1-peer: cannot write %s: %s\n", g.opt.report, strerror(errno));
      g1_script_free(&script);
      return 1;
    }
    fclose(f);
  }
  if (g.opt.samples != NULL) {
    g.samples = fopen(g.opt.samples, "w");
    if (g.samples == NULL) {
      fprintf(stderr, "lapsurgie-g1-peer: cannot write %s: %s\n", g.opt.samples, strerror(errno));
      g1_script_free(&script);
      return 1;
    }
    setvbuf(g.samples, NULL, _IOFBF, 1 << 20);
  }

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  pthread_mutex_init(&g.lock, NULL);
  g1_robot_init(&g, &script);
  g.t0 = g1_now_monotonic();
  int rc = 0;
  if (g1_dds_open(&g) != 0) {
    fprintf(stderr, "lapsurgie-g1-peer: DDS error: %s\n", g.dds.error);
    rc = 1;
  } else {
    rc = g1_run(&g, &script);
    if (g1_dds_poll_matches(&g.dds) != 0 && rc == 0) rc = 1;
  }
  pthread_mutex_lock(&g.lock);
  g.closing = true;
  if (g.samples != NULL && (fflush(g.samples) != 0 || ferror(g.samples))) g.samples_failed = true;
  pthread_mutex_unlock(&g.lock);
  if (g1_write_report(&g, version_line) != 0) {
    fprintf(stderr, "lapsurgie-g1-peer: cannot write %s: %s\n", g.opt.report, strerror(errno));
    if (rc == 0) rc = 1;
  }
  g1_dds_close(&g.dds);
  if (g.samples != NULL && fclose(g.samples) != 0) g.samples_failed = true;
  if (g.samples_failed) {
    fprintf(stderr, "lapsurgie-g1-peer: writing %s failed\n", g.opt.samples);
    if (rc == 0) rc = 1;
  }
  g1_script_free(&script);
  g1_errors_free(&g.errors);
  pthread_mutex_destroy(&g.lock);
  return rc;
}
