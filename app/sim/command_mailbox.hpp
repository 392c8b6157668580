#pragma once
// Where the DDS callback threads leave commands for the simulation loop.
// Posting takes a mutex briefly; the loop takes everything with try_lock and
// never waits (what it misses it takes next cycle). Every command is kept,
// in order, up to a bound per kind (a stalled loop must not grow memory
// without limit); beyond it the oldest are dropped and counted.

#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "lapsurgie/sim/commands.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::app {

struct MailboxContents {
  std::vector<std::pair<teleop::Arm, sim::ServoCpCommand>> servo;
  std::vector<std::pair<teleop::Arm, sim::JawCommand>> jaw;

  void clear() {
    servo.clear();
    jaw.clear();
  }
};

class CommandMailbox {
 public:
  static constexpr std::size_t kCapacity = 256;  ///< per kind: half a second at 500 Hz

  CommandMailbox();

  void post_servo(teleop::Arm arm, sim::ServoCpCommand command);
  void post_jaw(teleop::Arm arm, const sim::JawCommand& command);

  /// Swaps the pending commands into `into` (which must be empty; its
  /// capacity is reused, so the loop allocates nothing). False when a poster
  /// holds the lock right now.
  bool take(MailboxContents& into);

  /// Commands dropped because the loop did not take them in time.
  [[nodiscard]] std::uint64_t dropped() const;

  /// A message the link could not pass on at all (topic: why), for the log;
  /// all are counted, the first kCapacity pending ones kept.
  void post_rejected(const std::string& topic, const std::string& problem);
  /// The rejection texts since the last call (main thread; may wait briefly).
  std::vector<std::string> take_rejected();
  [[nodiscard]] std::uint64_t rejected() const;

 private:
  mutable std::mutex mutex_;
  MailboxContents pending_;
  std::uint64_t dropped_ = 0;
  std::vector<std::string> rejected_texts_;
  std::uint64_t rejected_ = 0;
};

}  // namespace lapsurgie::app
