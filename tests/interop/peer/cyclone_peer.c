/* lapsurgie-cyclone-peer: plays dVRK's ROS 2 stack (MTML, MTMR, console
 * pedals) on Cyclone DDS and watches what the console commands. See
 * tests/interop/README.md for the options, scenarios and report. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/version.h"
#include "peer.h"
#include "peer_dds.h"
#include "peer_echo.h"
#include "peer_report.h"
#include "peer_rogue.h"

#ifndef LAPSURGIE_PEER_VERSION
#define LAPSURGIE_PEER_VERSION "0"
#endif
static const char version_line[] =
    "lapsurgie-cyclone-peer " LAPSURGIE_PEER_VERSION " (Eclipse Cyclone DDS " DDS_VERSION ")";

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static void usage(FILE *f) {
  fprintf(f,
          "usage: lapsurgie-cyclone-peer [options]\n"
          "  --domain N         DDS domain id (0-232, default 0)\n"
          "  --prefix /P        topic prefix of the humanoid side (default /lapsurgie)\n"
          "  --rate HZ          master publish rate (10-2000, default 500)\n"
          "  --run-for S        seconds to run after matching (default: scenario + 0.5)\n"
          "  --report FILE      write the JSON report there at exit\n"
          "  --scenario NAME    %s (default drive)\n"
          "  --wait-match S     wait up to S s for the console to match (default 10)\n"
          "  --loopback         Cyclone on 127.0.0.1 only, unicast discovery\n"
          "  --echo             no masters: a reliable reader on every console output, as\n"
          "                     `ros2 topic echo` (until --run-for or SIGINT)\n"
          "  --echo-best-effort the same readers BEST_EFFORT (implies --echo)\n"
          "  --rogue            no masters: an unauthenticated participant that writes servo_cp,\n"
          "                     jaw/servo_jp, forged measured_cp and operating_state at --rate\n"
          "                     (default 200) and reads every console and robot topic, for\n"
          "                     --run-for (default 5 s); the report counts what got through\n"
          "  --verbose          progress on stderr\n"
          "  --version, --help\n",
          peer_scenario_names());
}

static int usage_error(const char *fmt, const char *arg) {
  fputs("lapsurgie-cyclone-peer: ", stderr);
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

/* 0: run; 1: done (help/version printed); 2: usage error. */
static int parse_args(int argc, char **argv, peer_options *o) {
  memset(o, 0, sizeof *o);
  snprintf(o->prefix, sizeof o->prefix, "/lapsurgie");
  o->rate = 500.0;
  o->run_for = -1.0;
  o->scenario = "drive";
  o->wait_match = 10.0;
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
    if (strcmp(a, "--verbose") == 0) {
      o->verbose = true;
      continue;
    }
    if (strcmp(a, "--echo") == 0 || strcmp(a, "--echo-best-effort") == 0) {
      o->echo = true;
      o->echo_best_effort = o->echo_best_effort || strcmp(a, "--echo-best-effort") == 0;
      continue;
    }
    if (strcmp(a, "--rogue") == 0) {
      o->rogue = true;
      continue;
    }
    static const char *const valued[] = {"--domain", "--prefix",   "--rate",      "--run-for",
                                         "--report", "--scenario", "--wait-match"};
    bool known = false;
    for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++) known = known || strcmp(a, valued[k]) == 0;
    if (!known) return usage_error("unknown option %s", a);
    if (i + 1 >= argc) return usage_error("%s needs a value", a);
    const char *v = argv[++i];
    double d = 0.0;
    if (strcmp(a, "--domain") == 0) {
      if (!parse_double(v, 0, 232, &d) || d != floor(d)) return usage_error("bad --domain %s", v);
      o->domain = (uint32_t)d;
    } else if (strcmp(a, "--prefix") == 0) {
      size_t n = strlen(v);
      if (n < 2 || v[0] != '/' || v[n - 1] == '/' || n >= sizeof o->prefix)
        return usage_error("bad --prefix %s (like /lapsurgie)", v);
      snprintf(o->prefix, sizeof o->prefix, "%s", v);
    } else if (strcmp(a, "--rate") == 0) {
      if (!parse_double(v, 10, 2000, &o->rate)) return usage_error("bad --rate %s (10-2000)", v);
      o->rate_set = true;
    } else if (strcmp(a, "--run-for") == 0) {
      if (!parse_double(v, 0.001, 86400, &o->run_for)) return usage_error("bad --run-for %s", v);
    } else if (strcmp(a, "--report") == 0) {
      if (*v == '\0') return usage_error("empty --report%s", "");
      o->report = v;
    } else if (strcmp(a, "--scenario") == 0) {
      peer_scenario probe;
      if (!peer_scenario_init(&probe, v)) return usage_error("unknown --scenario %s", v);
      o->scenario = v;
    } else {
      if (!parse_double(v, 0, 3600, &o->wait_match)) return usage_error("bad --wait-match %s", v);
    }
  }
  return 0;
}

static void sleep_until(double t_mono) {
  struct timespec ts;
  ts.tv_sec = (time_t)floor(t_mono);
  ts.tv_nsec = (long)((t_mono - floor(t_mono)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !stop_requested) {
  }
}

static int dds_error(const peer_dds *dds) {
  fprintf(stderr, "lapsurgie-cyclone-peer: DDS error: %s\n", dds->error);
  return 1;
}

/* The master loop: publishes the scenario at --rate for run_for seconds. */
static int run(const peer_options *opt, peer_scenario *sc, peer_dds *dds, peer_record *rec,
               peer_run_info *info, double run_for) {
  const double period = 1.0 / opt->rate;
  const double start = peer_now_monotonic();
  info->start_system = peer_now_system();
  double joy_last[3] = {-1e9, -1e9, -1e9};
  bool joy_state[3] = {false, false, false};
  double next_poll = 0.0;
  for (uint64_t k = 0; !stop_requested; k++) {
    double t = (double)k * period;
    if (t > run_for) break;
    sleep_until(start + t);
    if (peer_now_monotonic() - (start + t) > period) info->late_cycles++;
    peer_master_out out[PEER_ARMS];
    peer_pedals pedals;
    peer_scenario_step(sc, t, out, &pedals);
    for (int a = 0; a < PEER_ARMS; a++) {
      if (!out[a].publish) continue;
      peer_stamp st = peer_now_stamp();
      peer_record_sent(rec, a, st); /* before the write: the answer may be fast */
      if (peer_write_pose(dds, a, &out[a], st) != 0) return dds_error(dds);
      if (peer_write_gripper(dds, a, out[a].gripper, st) != 0) return dds_error(dds);
    }
    const bool now_joy[3] = {pedals.clutch, pedals.operator_present, pedals.camera};
    for (int j = 0; j < 3; j++) {
      /* On change, and at 10 Hz. */
      if (now_joy[j] != joy_state[j] || joy_last[j] < -1.0 || t - joy_last[j] >= 0.1 - 1e-9) {
        if (peer_write_joy(dds, j, now_joy[j], peer_now_stamp()) != 0) return dds_error(dds);
        joy_state[j] = now_joy[j];
        joy_last[j] = t;
      }
    }
    if (t >= next_poll) {
      if (peer_dds_poll_matches(dds) != 0) return dds_error(dds);
      next_poll = t + 0.1;
    }
    info->cycles++;
    info->ran_s = t;
  }
  return 0;
}

int main(int argc, char **argv) {
  peer_options opt;
  int pa = parse_args(argc, argv, &opt);
  if (pa == 1) return 0;
  if (pa != 0) return 2;

  peer_scenario sc;
  peer_scenario_init(&sc, opt.scenario);
  double run_for = opt.run_for < 0 ? sc.duration + 0.5 : opt.run_for;

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (opt.echo && opt.rogue) return usage_error("--echo and --rogue exclude each other%s", "");
  if (opt.echo) return peer_echo_run(&opt, version_line, &stop_requested);
  if (opt.rogue) return peer_rogue_run(&opt, version_line, &stop_requested);

  peer_record rec;
  peer_record_init(&rec);
  peer_dds dds;
  peer_run_info info;
  memset(&info, 0, sizeof info);
  info.version_line = version_line;
  info.run_for_s = run_for;
  int rc = 0;
  if (peer_dds_open(&dds, &opt, &rec) != 0) {
    rc = dds_error(&dds);
    peer_dds_close(&dds);
    peer_record_fini(&rec);
    return rc;
  }
  if (opt.verbose)
    fprintf(stderr, "%s: domain %u, scenario %s, waiting up to %.1f s for the console\n",
            version_line, opt.domain, sc.name, opt.wait_match);

  const double wait_start = peer_now_monotonic();
  for (;;) {
    if (peer_dds_poll_matches(&dds) != 0) {
      rc = dds_error(&dds);
      break;
    }
    info.waited_s = peer_now_monotonic() - wait_start;
    if (peer_dds_console_matched(&dds)) {
      info.matched = true;
      break;
    }
    if (info.waited_s >= opt.wait_match || stop_requested) break;
    sleep_until(peer_now_monotonic() + 0.02);
  }
  if (rc == 0 && !info.matched)
    fprintf(stderr,
            "lapsurgie-cyclone-peer: the console did not match within %.1f s; running anyway\n",
            opt.wait_match);
  else if (rc == 0 && opt.verbose)
    fprintf(stderr, "matched after %.3f s; running %.2f s\n", info.waited_s, run_for);

  if (rc == 0) rc = run(&opt, &sc, &dds, &rec, &info, run_for);
  if (rc == 0) {
    /* Let the answers to the last samples arrive. */
    sleep_until(peer_now_monotonic() + 0.3);
    if (peer_dds_poll_matches(&dds) != 0) rc = dds_error(&dds);
  }
  if (opt.report != NULL && peer_write_report(opt.report, &opt, &sc, &dds, &rec, &info) != 0) {
    fprintf(stderr, "lapsurgie-cyclone-peer: cannot write %s: %s\n", opt.report, strerror(errno));
    if (rc == 0) rc = 1;
  }
  if (opt.verbose)
    fprintf(stderr, "ran %.2f s, %llu cycles (%llu late); servo_cp received left %llu right %llu\n",
            info.ran_s, (unsigned long long)info.cycles, (unsigned long long)info.late_cycles,
            (unsigned long long)rec.servo[PEER_LEFT].received,
            (unsigned long long)rec.servo[PEER_RIGHT].received);
  peer_dds_close(&dds);
  peer_record_fini(&rec);
  return rc;
}
