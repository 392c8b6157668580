// The interactive master: streams the hands the GUI's master pad moves, in
// real time from its own thread, and refuses what it cannot stream.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"
#include "lapsurgie/devices/interactive_master.hpp"

namespace lapsurgie::devices {
namespace {

using teleop::Arm;

struct Recorded {
  std::mutex mutex;
  std::vector<std::pair<Arm, teleop::MasterSample>> samples;

  std::size_t count(Arm arm) {
    const std::lock_guard lock(mutex);
    std::size_t n = 0;
    for (const auto& [sample_arm, sample] : samples) n += sample_arm == arm ? 1 : 0;
    return n;
  }
};

MasterSink recording_sink(Recorded& recorded) {
  MasterSink sink;
  sink.sample = [&recorded](Arm arm, const teleop::MasterSample& sample) {
    const std::lock_guard lock(recorded.mutex);
    recorded.samples.emplace_back(arm, sample);
  };
  return sink;
}

// The DDS tests' polling wait, with the masters' 10 s.
bool wait_for(const std::function<bool()>& condition) {
  return dds::testing::wait_until(condition, std::chrono::seconds(10));
}

InteractiveMasterOptions at_rate(double stream_rate_hz) {
  InteractiveMasterOptions options;
  options.stream_rate_hz = stream_rate_hz;
  return options;
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

std::shared_ptr<InteractiveHands> resting_hands() {
  return std::make_shared<InteractiveHands>(std::array<Eigen::Isometry3d, 2>{at(-0.1, 0, 0), at(0.1, 0, 0)});
}

TEST(InteractiveMaster, StreamsEachArmsHandAtAboutTheRate) {
  const double rate_hz = 500.0;
  auto master = make_interactive_master(resting_hands(), at_rate(rate_hz));
  ASSERT_TRUE(master) << master.error().message;
  EXPECT_EQ((*master)->describe(), "interactive master (mouse and keyboard), 500 Hz");
  EXPECT_FALSE((*master)->finished()) << "a live master never ends";
  Recorded recorded;
  const auto started = std::chrono::steady_clock::now();
  ASSERT_TRUE((*master)->start(recording_sink(recorded)));
  ASSERT_TRUE(wait_for([&] { return recorded.count(Arm::left) >= 20 && recorded.count(Arm::right) >= 20; }));
  (*master)->stop();
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // A slow machine may deliver fewer samples, never a burst of more.
  const double most = 1.5 * rate_hz * elapsed_s + 5.0;
  EXPECT_LE(static_cast<double>(recorded.count(Arm::left)), most);
  EXPECT_LE(static_cast<double>(recorded.count(Arm::right)), most);
  const std::lock_guard lock(recorded.mutex);
  std::int64_t last_stamp = 0;
  for (const auto& [arm, sample] : recorded.samples) {
    EXPECT_EQ(sample.t, 0.0) << "the sink stamps loop time";
    EXPECT_GT(sample.stamp_ns, 0);
    EXPECT_GE(sample.stamp_ns, last_stamp) << "source stamps never go back";
    last_stamp = sample.stamp_ns;
    EXPECT_NEAR(sample.master_T_m.translation().x(), arm == Arm::left ? -0.1 : 0.1, 1e-15);
    EXPECT_EQ(sample.gripper, 0.0);
  }
}

TEST(InteractiveMaster, FollowsThePoseAndGripperThePadSets) {
  auto hands = resting_hands();
  auto master = make_interactive_master(hands);
  ASSERT_TRUE(master) << master.error().message;
  Recorded recorded;
  ASSERT_TRUE((*master)->start(recording_sink(recorded)));
  EXPECT_FALSE((*master)->start(recording_sink(recorded))) << "a second start is refused";

  hands->set_pose(Arm::right, at(0.12, -0.03, 0.05));
  hands->set_gripper(Arm::right, 0.7);
  ASSERT_TRUE(wait_for([&] {
    const std::lock_guard lock(recorded.mutex);
    for (const auto& [arm, sample] : recorded.samples) {
      if (arm == Arm::right && sample.gripper == 0.7 &&
          sample.master_T_m.translation().isApprox(Eigen::Vector3d(0.12, -0.03, 0.05))) {
        return true;
      }
    }
    return false;
  }));
  // The other hand stays where it was.
  const std::size_t left_before = recorded.count(Arm::left);
  ASSERT_TRUE(wait_for([&] { return recorded.count(Arm::left) > left_before + 5; }));
  (*master)->stop();
  const std::lock_guard lock(recorded.mutex);
  for (const auto& [arm, sample] : recorded.samples) {
    if (arm != Arm::left) continue;
    EXPECT_NEAR(sample.master_T_m.translation().x(), -0.1, 1e-15);
    EXPECT_EQ(sample.gripper, 0.0);
  }
}

TEST(InteractiveMaster, NoSinkCallAfterStopReturns) {
  auto master = make_interactive_master(resting_hands(), at_rate(10000.0));
  ASSERT_TRUE(master) << master.error().message;
  std::atomic<bool> stopped{false};
  std::atomic<int> calls{0};
  std::atomic<int> late_calls{0};
  MasterSink sink;
  sink.sample = [&](Arm, const teleop::MasterSample&) {
    ++calls;
    if (stopped) ++late_calls;
  };
  ASSERT_TRUE((*master)->start(sink));
  ASSERT_TRUE(wait_for([&] { return calls > 50; }));
  (*master)->stop();
  stopped = true;
  // Many periods at 10 kHz: a stream that went on would show here.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(late_calls, 0);
  (*master)->stop();  // a second stop is harmless
  EXPECT_EQ(late_calls, 0);
}

TEST(InteractiveMaster, RefusesNoHandsAndARateOutsideItsRange) {
  auto no_hands = make_interactive_master(nullptr);
  ASSERT_FALSE(no_hands);
  EXPECT_NE(no_hands.error().message.find("no hands"), std::string::npos) << no_hands.error().message;
  for (double rate : {9.9, 10000.1, 0.0, -500.0, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity()}) {
    auto master = make_interactive_master(resting_hands(), at_rate(rate));
    ASSERT_FALSE(master) << rate;
    EXPECT_NE(master.error().message.find("stream rate must be 10–10000 Hz"), std::string::npos)
        << master.error().message;
  }
  for (double rate : {10.0, 10000.0}) {
    auto master = make_interactive_master(resting_hands(), at_rate(rate));
    EXPECT_TRUE(master) << rate;
  }
}

}  // namespace
}  // namespace lapsurgie::devices
