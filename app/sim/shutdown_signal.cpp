#include "shutdown_signal.hpp"

#include <atomic>
#include <csignal>

namespace lapsurgie::app {
namespace {

std::atomic<bool> requested{false};
std::atomic<int> received{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "signal handlers may only touch lock-free atomics");

void on_shutdown_signal(int signal_number) {
  received.store(signal_number, std::memory_order_relaxed);
  requested.store(true, std::memory_order_release);
}

}  // namespace

bool install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_shutdown_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  return sigaction(SIGINT, &action, nullptr) == 0 && sigaction(SIGTERM, &action, nullptr) == 0;
}

bool shutdown_requested() { return requested.load(std::memory_order_acquire); }

int shutdown_signal() { return received.load(std::memory_order_relaxed); }

}  // namespace lapsurgie::app
