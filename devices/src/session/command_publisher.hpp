#pragma once
// The console's publisher thread: the loop thread offers each cycle's
// CommandFrame and returns at once; this thread takes the newest frame and
// writes it to DDS. Fast DDS's write() on a RELIABLE writer takes locks that
// its own (ordinary-priority) threads hold too, without priority
// inheritance: called from the SCHED_FIFO loop, a reader that acknowledges
// or asks for repairs delays the next cycle (bench/loop_lateness.py). Here
// the loop only copies the frame into a lock-free slot and bumps a futex
// word; it never waits for this thread, and a frame this thread had no time
// for is replaced by the newer one (counted): a command stream wants the
// newest command, not every one.
//
// A console state that was due is never lost with an overwritten frame: the
// "due" and the last event's status text are sticky until a state went out.

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include "lapsurgie/common/latest_slot.hpp"
#include "lapsurgie/devices/dds/command_frame.hpp"
#include "lapsurgie/devices/session_report.hpp"

namespace lapsurgie::devices {

/// SCHED_FIFO priority of the publisher thread, where granted: below the
/// loop (teleop::kLoopPriority, 80) so that it never delays a cycle, and
/// below the threads that feed the loop (teleop::kInputStreamPriority, 70);
/// above everything without real-time priority (the GUI, video, Fast DDS's
/// own threads), so that a command is written within a fraction of a cycle
/// on a busy machine.
inline constexpr int kPublisherPriority = 60;

/// What the publisher's slot holds: a frame with the sticky console-state
/// requests (counts the publisher compares with those it served).
struct SlottedFrame {
  dds::CommandFrame frame;
  std::uint64_t state_requests = 0;  ///< console states due so far
  std::uint64_t status_updates = 0;  ///< frames with events so far
};

class CommandPublisher {
 public:
  struct Callbacks {
    /// The frame's commands (RobotLink::publish_commands). Publisher thread.
    std::function<void(const dds::CommandFrame&)> commands;
    /// A console state from the frame; `with_status`: events happened since
    /// the last state that went out and the frame's status_text is the last
    /// one's message (otherwise the state carries no status). Publisher thread.
    std::function<void(const dds::CommandFrame&, bool with_status)> console_state;
  };

  /// `realtime`: ask for SCHED_FIFO kPublisherPriority (tests run without).
  explicit CommandPublisher(Callbacks callbacks, bool realtime = true);
  ~CommandPublisher();  ///< stop()
  CommandPublisher(const CommandPublisher&) = delete;
  CommandPublisher& operator=(const CommandPublisher&) = delete;

  void start();
  /// Publishes what is still in the slot (the last frame), then joins. No
  /// offer() may run during or after it. The statistics are final afterwards.
  void stop();

  /// Loop thread (one producer): copies the frame into the slot and wakes
  /// the publisher thread. Never blocks, never allocates, never calls DDS.
  void offer(const dds::CommandFrame& frame) noexcept;

  /// Any thread; exact after stop() (offered = published + overwritten).
  [[nodiscard]] CommandHandoffStatistics statistics() const;

 private:
  void run();
  void publish(const SlottedFrame& slotted);

  Callbacks callbacks_;
  bool realtime_requested_;
  LatestSlot<SlottedFrame> slot_;
  /// Bumped after each commit (and by stop): the publisher waits on it (a
  /// futex: libstdc++ waits on a 32-bit atomic's own address, no mutex).
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;

  // Offer side (loop thread only).
  std::uint64_t state_requests_ = 0;
  std::uint64_t status_updates_ = 0;
  teleop::EventText last_status_;

  // Publisher side (publisher thread only).
  std::uint64_t states_published_for_ = 0;  ///< state_requests of the last state written
  std::uint64_t status_published_for_ = 0;  ///< status_updates of the last state written

  std::atomic<std::uint64_t> offered_{0};
  std::atomic<std::uint64_t> overwritten_{0};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> console_states_{0};
  std::atomic<bool> realtime_{false};
};

}  // namespace lapsurgie::devices
