#include "lapsurgie/teleop/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

namespace lapsurgie::teleop {

bool make_current_thread_realtime(int priority) {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  sched_param parameters{};
  parameters.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters) == 0;
}

bool lock_process_memory() {
  // MCL_ONFAULT: pages are locked as they are first touched, not populated at
  // mmap time; populating every new mapping of a GUI process (thread stacks,
  // software-GL buffers) held the address-space lock for tens of ms.
  static const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0;
  return locked;
}

}  // namespace lapsurgie::teleop
