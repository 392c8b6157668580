#include "command_mailbox.hpp"

namespace lapsurgie::app {

CommandMailbox::CommandMailbox() {
  pending_.servo.reserve(kCapacity);
  pending_.jaw.reserve(kCapacity);
}

void CommandMailbox::post_servo(teleop::Arm arm, sim::ServoCpCommand command) {
  const std::lock_guard lock(mutex_);
  if (pending_.servo.size() >= kCapacity) {
    pending_.servo.erase(pending_.servo.begin());
    ++dropped_;
  }
  pending_.servo.emplace_back(arm, std::move(command));
}

void CommandMailbox::post_jaw(teleop::Arm arm, const sim::JawCommand& command) {
  const std::lock_guard lock(mutex_);
  if (pending_.jaw.size() >= kCapacity) {
    pending_.jaw.erase(pending_.jaw.begin());
    ++dropped_;
  }
  pending_.jaw.emplace_back(arm, command);
}

bool CommandMailbox::take(MailboxContents& into) {
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  into.clear();
  std::swap(into.servo, pending_.servo);
  std::swap(into.jaw, pending_.jaw);
  return true;
}

std::uint64_t CommandMailbox::dropped() const {
  const std::lock_guard lock(mutex_);
  return dropped_;
}

void CommandMailbox::post_rejected(const std::string& topic, const std::string& problem) {
  const std::lock_guard lock(mutex_);
  ++rejected_;
  if (rejected_texts_.size() < kCapacity) rejected_texts_.push_back(topic + ": " + problem);
}

std::vector<std::string> CommandMailbox::take_rejected() {
  const std::lock_guard lock(mutex_);
  std::vector<std::string> taken;
  taken.swap(rejected_texts_);
  return taken;
}

std::uint64_t CommandMailbox::rejected() const {
  const std::lock_guard lock(mutex_);
  return rejected_;
}

}  // namespace lapsurgie::app
