#include "task_event_relay.hpp"

#include <array>
#include <string_view>
#include <utility>

#include "lapsurgie/study/study_types.hpp"
#include "sim_setup.hpp"

namespace lapsurgie::app {
namespace {

constexpr std::array kKinds{sim::TaskEventKind::touch,   sim::TaskEventKind::grasp,
                            sim::TaskEventKind::release, sim::TaskEventKind::placed,
                            sim::TaskEventKind::dropped, sim::TaskEventKind::handoff,
                            sim::TaskEventKind::error};

}  // namespace

TaskEventHandover::TaskEventHandover() {
  unsent_.reserve(kReserve);
  events_.reserve(kReserve);
}

void TaskEventHandover::offer(std::vector<sim::TaskEvent>&& events) {
  for (sim::TaskEvent& event : events) unsent_.push_back(std::move(event));
  if (unsent_.empty()) return;
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the reader holds it: next cycle
  for (sim::TaskEvent& event : unsent_) events_.push_back(std::move(event));
  unsent_.clear();
}

void TaskEventHandover::flush() {
  const std::lock_guard lock(mutex_);
  for (sim::TaskEvent& event : unsent_) events_.push_back(std::move(event));
  unsent_.clear();
}

std::vector<sim::TaskEvent> TaskEventHandover::take() {
  std::vector<sim::TaskEvent> taken;
  taken.reserve(kReserve);  // outside the lock: the loop's side keeps its reserve
  const std::lock_guard lock(mutex_);
  taken.swap(events_);
  return taken;
}

std::string describe(const sim::TaskEvent& event) {
  std::string out(sim::key(event.kind));
  if (event.error) out += " " + std::string(study::key(*event.error));
  if (event.arm) out += " " + std::string(teleop::to_string(*event.arm));
  if (event.ring >= 0) out += " ring " + std::to_string(event.ring);
  if (event.peg >= 0) out += " peg " + std::to_string(event.peg);
  if (!event.detail.empty()) out += ": " + event.detail;
  return out;
}

void TaskTally::add(const sim::TaskEvent& event) {
  ++kinds_[std::string(sim::key(event.kind))];
  if (event.error) ++errors_[std::string(study::key(*event.error))];
}

nlohmann::ordered_json TaskTally::to_json(const sim::PegTransferTask& task) const {
  // Every kind and every error type, zero when none came: a reader needs no defaults.
  const auto count = [](const std::map<std::string, std::uint64_t>& counts, std::string_view key) {
    const auto it = counts.find(std::string(key));
    return it != counts.end() ? it->second : std::uint64_t{0};
  };
  nlohmann::ordered_json events = nlohmann::ordered_json::object();
  for (const sim::TaskEventKind kind : kKinds) events[std::string(sim::key(kind))] = count(kinds_, sim::key(kind));
  nlohmann::ordered_json errors = nlohmann::ordered_json::object();
  for (const study::ErrorType type : study::kErrorTypes) {
    errors[std::string(study::key(type))] = count(errors_, study::key(type));
  }
  nlohmann::ordered_json rings = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < task.ring_count(); ++i) {
    const int ring = static_cast<int>(i);
    const auto holder = task.holder(ring);
    rings.push_back({{"peg", task.peg_of(ring)},
                     {"held_by", holder ? nlohmann::ordered_json(std::string(teleop::to_string(*holder)))
                                        : nlohmann::ordered_json(nullptr)}});
  }
  return {{"events", std::move(events)}, {"errors", std::move(errors)}, {"rings", std::move(rings)}};
}

TaskEventRelay::TaskEventRelay(devices::dds::TaskEventPublisher* publisher, double t0, bool quiet)
    : publisher_(publisher), t0_(t0), quiet_(quiet) {}

void TaskEventRelay::relay(const std::vector<sim::TaskEvent>& events) {
  for (const sim::TaskEvent& event : events) {
    if (publisher_ != nullptr) publisher_->publish(event);
    tally_.add(event);
    ++relayed_;
    if (!quiet_) print_sim_event(event.t - t0_, "task", describe(event));
  }
}

}  // namespace lapsurgie::app
