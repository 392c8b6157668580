#include "command_publisher.hpp"

#include <utility>

#include "lapsurgie/devices/internal_error.hpp"
#include "lapsurgie/teleop/realtime.hpp"

namespace lapsurgie::devices {
namespace {

// offer() wakes the publisher with std::atomic<uint32_t>::notify_one. In
// libstdc++ a waitable type of the futex word's size waits on its own
// address with FUTEX_WAIT and notify is one FUTEX_WAKE when a waiter is
// counted: no mutex that the loop thread could block on (a type of another
// size would go through a mutex-guarded proxy on platforms without futexes).
#if defined(__GLIBCXX__)
static_assert(std::__platform_wait_uses_type<std::uint32_t>,
              "std::atomic<uint32_t>::wait/notify must be a plain futex here");
#endif

}  // namespace

CommandPublisher::CommandPublisher(Callbacks callbacks, bool realtime)
    : callbacks_(std::move(callbacks)), realtime_requested_(realtime) {}

CommandPublisher::~CommandPublisher() { stop(); }

void CommandPublisher::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] {
    if (realtime_requested_) realtime_ = teleop::make_current_thread_realtime(kPublisherPriority);
    run();
  });
}

void CommandPublisher::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
  thread_.join();
}

void CommandPublisher::offer(const dds::CommandFrame& frame) noexcept {
  SlottedFrame& slotted = slot_.write_buffer();
  slotted.frame = frame;
  if (frame.console_state_due || frame.new_status) ++state_requests_;
  // The status text stays the last event's until a newer event replaces it,
  // so that a frame overwritten with its event's text does not take the
  // text along: the next frame carries it, and status_updates says it is new.
  if (frame.new_status) {
    ++status_updates_;
    last_status_ = frame.status_text;
  } else {
    slotted.frame.status_text = last_status_;
  }
  slotted.state_requests = state_requests_;
  slotted.status_updates = status_updates_;
  offered_.fetch_add(1, std::memory_order_relaxed);
  if (slot_.commit()) overwritten_.fetch_add(1, std::memory_order_relaxed);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
}

void CommandPublisher::run() {
  for (;;) {
    // Read before taking: a frame committed after the take bumps wake_
    // past `seen`, so the wait below returns at once for it.
    const std::uint32_t seen = wake_.load(std::memory_order_acquire);
    const bool stopping = stop_.load(std::memory_order_acquire);
    if (const SlottedFrame* slotted = slot_.take()) publish(*slotted);
    // stop() runs after the last offer: what was in the slot went out above.
    if (stopping) return;
    wake_.wait(seen, std::memory_order_acquire);
  }
}

void CommandPublisher::publish(const SlottedFrame& slotted) {
  // The publisher's exception boundary (internal_error.hpp): a throwing
  // write latches internal_error in the loop, which then publishes nothing.
  run_guarded("command publisher: commands", [&] {
    if (callbacks_.commands) callbacks_.commands(slotted.frame);
  });
  published_.fetch_add(1, std::memory_order_relaxed);
  if (slotted.state_requests == states_published_for_) return;
  states_published_for_ = slotted.state_requests;
  const bool with_status = slotted.status_updates != status_published_for_;
  status_published_for_ = slotted.status_updates;
  run_guarded("command publisher: console state", [&] {
    if (callbacks_.console_state) callbacks_.console_state(slotted.frame, with_status);
  });
  console_states_.fetch_add(1, std::memory_order_relaxed);
}

CommandHandoffStatistics CommandPublisher::statistics() const {
  CommandHandoffStatistics s;
  s.offered = offered_.load(std::memory_order_relaxed);
  s.published = published_.load(std::memory_order_relaxed);
  s.overwritten = overwritten_.load(std::memory_order_relaxed);
  s.console_states = console_states_.load(std::memory_order_relaxed);
  s.realtime = realtime_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace lapsurgie::devices
