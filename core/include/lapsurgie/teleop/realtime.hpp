#pragma once
// Wake-ups on time for a fixed-rate loop thread: no timer slack (default
// 50 µs) and SCHED_FIFO (priority 80 for the loop) where the process may have it (root or
// CAP_SYS_NICE). Returns whether SCHED_FIFO was granted; without it the loop
// still runs, with ordinary scheduling, and its owner says so.

namespace lapsurgie::teleop {

inline constexpr int kLoopPriority = 80;
/// Threads that feed the loop like a device driver (a simulated master's
/// stream): below the loop, above everything else (the GUI, DDS).
inline constexpr int kInputStreamPriority = 70;

bool make_current_thread_realtime(int priority = kLoopPriority);

/// mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT), once per process: a
/// page once touched is never paged out, so the loop never waits for the disk. Returns whether the memory is locked
/// (refused without CAP_IPC_LOCK beyond RLIMIT_MEMLOCK; the owner warns).
bool lock_process_memory();

}  // namespace lapsurgie::teleop
