/* --echo: the peer as `ros2 topic echo` on every console output (reliable). */
#ifndef LAPSURGIE_PEER_ECHO_H
#define LAPSURGIE_PEER_ECHO_H

#include <signal.h>

#include "peer.h"

/* Runs until *stop or --run-for, writes --report; the exit code. */
int peer_echo_run(const peer_options *opt, const char *version_line, volatile sig_atomic_t *stop);

#endif
