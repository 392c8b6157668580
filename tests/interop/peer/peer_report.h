/* The peer's JSON report (README.md describes its fields). */
#ifndef LAPSURGIE_PEER_REPORT_H
#define LAPSURGIE_PEER_REPORT_H

#include "peer.h"
#include "peer_dds.h"

typedef struct peer_run_info {
  const char *version_line;
  bool matched;        /* the console matched within --wait-match */
  double waited_s;     /* time spent waiting for it */
  double start_system; /* system clock (s) at scenario time 0 */
  double run_for_s;    /* requested (or default) run time after matching */
  double ran_s;        /* scenario time of the last cycle run */
  uint64_t cycles;     /* master cycles run */
  uint64_t late_cycles;
} peer_run_info;

/* 0 on success, -1 if the file cannot be written. */
int peer_write_report(const char *path, const peer_options *opt, const peer_scenario *sc,
                      const peer_dds *dds, peer_record *rec, const peer_run_info *run);

#endif
