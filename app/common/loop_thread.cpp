#include "loop_thread.hpp"

#include <iterator>

#include "lapsurgie/teleop/realtime.hpp"

namespace lapsurgie::app {

void EventHandover::offer(std::vector<teleop::Event> events) {
  for (teleop::Event& event : events) unsent_.push_back(std::move(event));
  if (unsent_.empty()) return;
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the reader holds it: next cycle
  for (teleop::Event& event : unsent_) events_.push_back(std::move(event));
  unsent_.clear();
}

std::vector<teleop::Event> EventHandover::take() {
  const std::lock_guard lock(mutex_);
  std::vector<teleop::Event> taken(std::make_move_iterator(events_.begin()), std::make_move_iterator(events_.end()));
  events_.clear();
  return taken;
}

void LoopThread::start(std::function<void(const teleop::CycleTiming&)> cycle) {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this, cycle = std::move(cycle)] {
    realtime_ = teleop::make_current_thread_realtime();
    loop_.run(cycle, stop_);
  });
}

void LoopThread::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

}  // namespace lapsurgie::app
