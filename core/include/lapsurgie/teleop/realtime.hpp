#pragma once
// Wake-ups on time for a fixed-rate loop thread: no timer slack (default
// 50 µs) and SCHED_FIFO priority 80 where the process may have it (root or
// CAP_SYS_NICE). Returns whether SCHED_FIFO was granted; without it the loop
// still runs, with ordinary scheduling, and its owner says so.

namespace lapsurgie::teleop {

bool make_current_thread_realtime();

}  // namespace lapsurgie::teleop
