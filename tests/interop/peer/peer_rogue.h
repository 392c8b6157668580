/* --rogue: the peer as an unauthenticated participant (Cyclone as built
 * here has no DDS-Security) that tries to command the robot and fake its
 * state, and listens to everything the console and the robot publish. */
#ifndef LAPSURGIE_PEER_ROGUE_H
#define LAPSURGIE_PEER_ROGUE_H

#include <signal.h>

#include "peer.h"

/* Runs for --run-for (default 5 s) or until *stop, writes --report; the exit code. */
int peer_rogue_run(const peer_options *opt, const char *version_line, volatile sig_atomic_t *stop);

#endif
