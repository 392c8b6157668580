#pragma once
// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT) for what the
// real-time loop shares with ordinary threads: while a real-time thread
// waits for it, the holder (a DDS callback, the GUI) runs at the waiter's
// priority, so a holder preempted by the GUI's painting cannot keep the
// loop or a master stream waiting for milliseconds. std::mutex cannot ask
// for this. Lockable: use it with std::lock_guard and std::unique_lock.

#include <pthread.h>

namespace lapsurgie::teleop {

class PriorityInheritanceMutex {
 public:
  PriorityInheritanceMutex() {
    pthread_mutexattr_t attributes;
    pthread_mutexattr_init(&attributes);
    pthread_mutexattr_setprotocol(&attributes, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&mutex_, &attributes);
    pthread_mutexattr_destroy(&attributes);
  }
  ~PriorityInheritanceMutex() { pthread_mutex_destroy(&mutex_); }
  PriorityInheritanceMutex(const PriorityInheritanceMutex&) = delete;
  PriorityInheritanceMutex& operator=(const PriorityInheritanceMutex&) = delete;

  void lock() { pthread_mutex_lock(&mutex_); }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }
  void unlock() { pthread_mutex_unlock(&mutex_); }

 private:
  pthread_mutex_t mutex_;
};

}  // namespace lapsurgie::teleop
