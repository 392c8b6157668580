// CommandPublisher: the loop's side (offer) never waits for the publisher
// thread, the newest frame wins, a due console state and an event's status
// survive overwritten frames, and stop() publishes the last frame.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lapsurgie/devices/internal_error.hpp"
#include "session/command_publisher.hpp"

namespace lapsurgie::devices {
namespace {

using dds::CommandFrame;

constexpr auto kPatience = std::chrono::seconds(30);  // a hang, not a timing limit

CommandFrame frame(std::uint64_t cycle) {
  CommandFrame f;
  f.cycle = cycle;
  f.stamp_ns = static_cast<std::int64_t>(cycle) * 1'000'000;
  for (dds::ArmCommand& arm : f.arms) {
    arm.published = true;
    arm.fresh = true;
    arm.jaw = 0.001 * static_cast<double>(cycle);
    arm.master_stamp_ns = static_cast<std::int64_t>(cycle);
    Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();
    base_T_ee.translation() = Eigen::Vector3d(0.3, 0.0, 1e-6 * static_cast<double>(cycle));
    arm.base_T_ee = dds::FramePose::from(base_T_ee);
  }
  return f;
}

bool whole(const CommandFrame& f) {
  for (const dds::ArmCommand& arm : f.arms) {
    if (arm.jaw != 0.001 * static_cast<double>(f.cycle) ||
        arm.master_stamp_ns != static_cast<std::int64_t>(f.cycle) ||
        arm.base_T_ee.isometry().translation().z() != 1e-6 * static_cast<double>(f.cycle)) {
      return false;
    }
  }
  return true;
}

struct StateSeen {
  std::uint64_t cycle = 0;
  bool with_status = false;
  std::string status;
};

/// Records what the publisher thread wrote; can hold it inside a write
/// until the test lets it go (a DDS write() stuck on a lock).
class Recorder {
 public:
  CommandPublisher::Callbacks callbacks() {
    CommandPublisher::Callbacks c;
    c.commands = [this](const CommandFrame& f) {
      std::unique_lock lock(mutex_);
      commands_.push_back(f.cycle);
      if (!whole(f)) ++torn_;
      changed_.notify_all();
      changed_.wait(lock, [&] { return !blocking_; });
    };
    c.console_state = [this](const CommandFrame& f, bool with_status) {
      const std::lock_guard lock(mutex_);
      states_.push_back(StateSeen{f.cycle, with_status, std::string(std::string_view(f.status_text))});
      changed_.notify_all();
    };
    return c;
  }
  void block() {
    const std::lock_guard lock(mutex_);
    blocking_ = true;
  }
  void release() {
    const std::lock_guard lock(mutex_);
    blocking_ = false;
    changed_.notify_all();
  }
  /// Waits (for the publisher thread, not for time) until cycle `c` was written.
  bool wait_for_command(std::uint64_t c) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, kPatience, [&] {
      for (std::uint64_t seen : commands_) {
        if (seen == c) return true;
      }
      return false;
    });
  }
  std::vector<std::uint64_t> commands() {
    const std::lock_guard lock(mutex_);
    return commands_;
  }
  std::vector<StateSeen> states() {
    const std::lock_guard lock(mutex_);
    return states_;
  }
  int torn() {
    const std::lock_guard lock(mutex_);
    return torn_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool blocking_ = false;
  std::vector<std::uint64_t> commands_;
  std::vector<StateSeen> states_;
  int torn_ = 0;
};

TEST(CommandPublisher, ABlockedWriteNeverBlocksOfferAndTheNewestFrameGoesOut) {
  Recorder recorder;
  CommandPublisher publisher(recorder.callbacks(), /*realtime=*/false);
  publisher.start();
  recorder.block();
  publisher.offer(frame(1));
  ASSERT_TRUE(recorder.wait_for_command(1)) << "the publisher thread never took the first frame";

  // The publisher thread is stuck inside the write of frame 1: the loop
  // keeps offering (a blocking offer would hang here) and frames pile up
  // in the slot, the newest replacing the older ones.
  constexpr std::uint64_t kOffered = 5000;
  for (std::uint64_t c = 2; c <= kOffered; ++c) publisher.offer(frame(c));
  const CommandHandoffStatistics during = publisher.statistics();
  EXPECT_EQ(during.offered, kOffered);
  EXPECT_EQ(during.published, 0u) << "still inside the first write";
  EXPECT_EQ(during.overwritten, kOffered - 2) << "frame 2 went into the empty slot, each later one replaced one";
  EXPECT_EQ(recorder.commands(), std::vector<std::uint64_t>{1});

  recorder.release();
  ASSERT_TRUE(recorder.wait_for_command(kOffered));
  publisher.stop();
  EXPECT_EQ(recorder.commands(), (std::vector<std::uint64_t>{1, kOffered})) << "the newest frame, nothing between";
  EXPECT_EQ(recorder.torn(), 0);
  const CommandHandoffStatistics after = publisher.statistics();
  EXPECT_EQ(after.offered, kOffered);
  EXPECT_EQ(after.published, 2u);
  EXPECT_EQ(after.offered, after.published + after.overwritten);
  EXPECT_FALSE(after.realtime) << "not asked for";
}

TEST(CommandPublisher, StopPublishesTheLastFrame) {
  Recorder recorder;
  CommandPublisher publisher(recorder.callbacks(), /*realtime=*/false);
  publisher.start();
  constexpr std::uint64_t kOffered = 300;
  for (std::uint64_t c = 1; c <= kOffered; ++c) publisher.offer(frame(c));
  publisher.stop();  // no wait before: whatever is still in the slot goes out now
  const std::vector<std::uint64_t> written = recorder.commands();
  ASSERT_FALSE(written.empty());
  EXPECT_EQ(written.back(), kOffered);
  for (std::size_t i = 1; i < written.size(); ++i) EXPECT_LT(written[i - 1], written[i]) << "in order";
  const CommandHandoffStatistics s = publisher.statistics();
  EXPECT_EQ(s.offered, kOffered);
  EXPECT_EQ(s.published, written.size());
  EXPECT_EQ(s.offered, s.published + s.overwritten);
  EXPECT_EQ(recorder.torn(), 0);
}

TEST(CommandPublisher, StopWhileAWriteIsStuckStillPublishesTheLastFrame) {
  Recorder recorder;
  CommandPublisher publisher(recorder.callbacks(), /*realtime=*/false);
  publisher.start();
  recorder.block();
  publisher.offer(frame(1));
  ASSERT_TRUE(recorder.wait_for_command(1));
  publisher.offer(frame(2));
  publisher.offer(frame(3));
  std::thread stopper([&] { publisher.stop(); });  // waits for the stuck write
  recorder.release();
  stopper.join();
  EXPECT_EQ(recorder.commands(), (std::vector<std::uint64_t>{1, 3}));
}

TEST(CommandPublisher, ADueStateAndAnEventsStatusSurviveOverwrittenFrames) {
  Recorder recorder;
  CommandPublisher publisher(recorder.callbacks(), /*realtime=*/false);
  publisher.start();
  recorder.block();
  publisher.offer(frame(1));  // no state due
  ASSERT_TRUE(recorder.wait_for_command(1));

  CommandFrame with_event = frame(2);
  with_event.console_state_due = true;
  with_event.new_status = true;
  with_event.status_text = "left: master sample 32 ms old (limit 20 ms): holding";
  publisher.offer(with_event);
  publisher.offer(frame(3));  // replaces frame 2 (state not due in itself, no event)
  publisher.offer(frame(4));
  recorder.release();
  ASSERT_TRUE(recorder.wait_for_command(4));

  // A periodic state without events since the last one: no status text.
  CommandFrame periodic = frame(5);
  periodic.console_state_due = true;
  publisher.offer(periodic);
  ASSERT_TRUE(recorder.wait_for_command(5));
  publisher.offer(frame(6));  // nothing due
  publisher.stop();

  EXPECT_EQ(recorder.commands(), (std::vector<std::uint64_t>{1, 4, 5, 6}));
  const std::vector<StateSeen> states = recorder.states();
  ASSERT_EQ(states.size(), 2u) << "one for the event (with frame 4), one periodic (frame 5)";
  EXPECT_EQ(states[0].cycle, 4u);
  EXPECT_TRUE(states[0].with_status);
  EXPECT_EQ(states[0].status, "left: master sample 32 ms old (limit 20 ms): holding");
  EXPECT_EQ(states[1].cycle, 5u);
  EXPECT_FALSE(states[1].with_status);
  EXPECT_EQ(publisher.statistics().console_states, 2u);
}

TEST(CommandPublisher, AThrowingWriteIsReportedAndPublishingGoesOn) {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::string> reported;
  std::vector<std::uint64_t> written;
  set_internal_error_handler([&](const std::string& what) {
    const std::lock_guard lock(mutex);
    reported.push_back(what);
    changed.notify_all();
  });
  CommandPublisher::Callbacks callbacks;
  callbacks.commands = [&](const CommandFrame& f) {
    if (f.cycle == 1) throw std::runtime_error("write failed");
    const std::lock_guard lock(mutex);
    written.push_back(f.cycle);
    changed.notify_all();
  };
  CommandPublisher publisher(std::move(callbacks), /*realtime=*/false);
  publisher.start();
  publisher.offer(frame(1));
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(changed.wait_for(lock, kPatience, [&] { return !reported.empty(); }));
  }
  publisher.offer(frame(2));
  publisher.stop();
  set_internal_error_handler({});
  ASSERT_EQ(reported.size(), 1u);
  EXPECT_NE(reported[0].find("command publisher"), std::string::npos) << reported[0];
  EXPECT_NE(reported[0].find("write failed"), std::string::npos) << reported[0];
  EXPECT_EQ(written, std::vector<std::uint64_t>{2});
}

}  // namespace
}  // namespace lapsurgie::devices
