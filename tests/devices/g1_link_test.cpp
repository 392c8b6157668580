// The G1's own DDS topics (rt/lowstate, rt/arm_sdk) over real Fast DDS on
// loopback: G1RobotLink and G1CommandLink in one process, and plain
// generated-type peers playing Unitree's publishers. Domains 180-189.

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"
#include "lapsurgie/devices/dds/g1_link.hpp"
#include "unitree_hg/msg/IMUState_PubSubTypes.h"
#include "unitree_hg/msg/LowCmd_PubSubTypes.h"
#include "unitree_hg/msg/LowState_PubSubTypes.h"
#include "unitree_hg/msg/MotorCmd_PubSubTypes.h"
#include "unitree_hg/msg/MotorState_PubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

namespace g1 = robot::g1;
using testing::Locked;
using testing::wait_until;
using unitree_hg::msg::dds_::LowCmd_;
using unitree_hg::msg::dds_::LowCmd_PubSubType;
using unitree_hg::msg::dds_::LowState_;
using unitree_hg::msg::dds_::LowState_PubSubType;

/// Domains 180 + n of this file.
DdsSettings g1_settings(int n) { return testing::settings_for(30 + n); }

std::mt19937_64 seeded(const char* test, std::uint64_t seed) {
  std::cout << "[ seed     ] " << test << ": seed = " << seed << "\n";
  return std::mt19937_64(seed);
}

/// Any finite float (denormals, -0, huge): a random bit pattern whose exponent is not all ones.
float random_float(std::mt19937_64& engine) {
  std::uniform_int_distribution<std::uint32_t> bits;
  for (;;) {
    const std::uint32_t b = bits(engine);
    if (((b >> 23) & 0xFFU) != 0xFFU) return std::bit_cast<float>(b);
  }
}

g1::LowState random_state(std::mt19937_64& engine) {
  std::uniform_int_distribution<std::uint32_t> bits;
  auto u8 = [&] { return static_cast<std::uint8_t>(bits(engine)); };
  auto i16 = [&] { return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits(engine))); };
  auto f = [&] { return random_float(engine); };
  g1::LowState s;
  s.version = {bits(engine), bits(engine)};
  s.mode_pr = u8();
  s.mode_machine = u8();
  s.tick = bits(engine);
  s.imu_state = g1::ImuState{{f(), f(), f(), f()}, {f(), f(), f()}, {f(), f(), f()}, {f(), f(), f()}, i16()};
  for (g1::MotorState& m : s.motor_state) {
    m = g1::MotorState{u8(), f(), f(), f(), f(), {i16(), i16()}, f(), {bits(engine), bits(engine)},
                       bits(engine), {bits(engine), bits(engine), bits(engine), bits(engine)}};
  }
  for (std::uint8_t& b : s.wireless_remote) b = u8();
  for (std::uint32_t& r : s.reserve) r = bits(engine);
  return s;
}

g1::LowCmd random_command(std::mt19937_64& engine) {
  std::uniform_int_distribution<std::uint32_t> bits;
  g1::LowCmd c;
  c.mode_pr = static_cast<std::uint8_t>(bits(engine));
  c.mode_machine = static_cast<std::uint8_t>(bits(engine));
  for (g1::MotorCmd& m : c.motor_cmd) {
    m = g1::MotorCmd{static_cast<std::uint8_t>(bits(engine)), random_float(engine), random_float(engine),
                     random_float(engine), random_float(engine), random_float(engine), bits(engine)};
  }
  for (std::uint32_t& r : c.reserve) r = bits(engine);
  return c;
}

/// Bit-exact equality of every field (the C layout covers each one, crc included).
template <typename Msg>
bool same_bits(const Msg& a, const Msg& b) {
  return g1::c_layout(a) == g1::c_layout(b);
}

/// Both ends in one process, recording the latest sample each received.
struct Pair {
  Locked<std::optional<g1::LowState>> lowstate;
  Locked<std::optional<g1::LowCmd>> arm_sdk;
  std::atomic<int> lowstate_calls{0};
  std::atomic<int> arm_sdk_calls{0};
  std::unique_ptr<G1CommandLink> command;
  std::unique_ptr<G1RobotLink> robot;

  explicit Pair(const DdsSettings& settings) {
    auto c = G1CommandLink::create(settings, G1CommandCallbacks{[this](const g1::LowState& s, double) {
      lowstate.with([&](std::optional<g1::LowState>& v) { v = s; });
      lowstate_calls.fetch_add(1);
    }});
    if (!c) throw std::runtime_error(c.error().message);
    command = std::move(c).value();
    auto r = G1RobotLink::create(settings, G1RobotCallbacks{[this](const g1::LowCmd& m, double) {
      arm_sdk.with([&](std::optional<g1::LowCmd>& v) { v = m; });
      arm_sdk_calls.fetch_add(1);
    }});
    if (!r) throw std::runtime_error(r.error().message);
    robot = std::move(r).value();
  }
  bool matched() const {
    const G1LinkStatistics c = command->statistics();
    const G1LinkStatistics r = robot->statistics();
    return c.matched_writers == 1 && c.matched_readers == 1 && r.matched_writers == 1 &&
           r.matched_readers == 1;
  }
  /// Publishes `state` (again while unseen: best effort may drop one) until it arrives.
  bool deliver(const g1::LowState& state) {
    return wait_until([&] {
      const auto seen = [&](std::optional<g1::LowState>& v) { return v && same_bits(*v, state); };
      if (lowstate.with(seen)) return true;
      robot->publish_lowstate(state);
      return false;
    });
  }
  bool deliver(const g1::LowCmd& cmd) {
    return wait_until([&] {
      const auto seen = [&](std::optional<g1::LowCmd>& v) { return v && same_bits(*v, cmd); };
      if (arm_sdk.with(seen)) return true;
      command->publish_arm_sdk(cmd);
      return false;
    });
  }
};

TEST(G1Link, TypeNamesAreExactlyUnitreesOnTheWire) {
  EXPECT_STREQ(LowCmd_PubSubType().getName(), "unitree_hg::msg::dds_::LowCmd_");
  EXPECT_STREQ(LowState_PubSubType().getName(), "unitree_hg::msg::dds_::LowState_");
  EXPECT_STREQ(unitree_hg::msg::dds_::MotorCmd_PubSubType().getName(), "unitree_hg::msg::dds_::MotorCmd_");
  EXPECT_STREQ(unitree_hg::msg::dds_::MotorState_PubSubType().getName(),
               "unitree_hg::msg::dds_::MotorState_");
  EXPECT_STREQ(unitree_hg::msg::dds_::IMUState_PubSubType().getName(), "unitree_hg::msg::dds_::IMUState_");
  EXPECT_STREQ(kG1LowStateTopic, "rt/lowstate");
  EXPECT_STREQ(kG1ArmSdkTopic, "rt/arm_sdk");

  const DdsSettings settings = g1_settings(0);
  testing::RawPeer peer(settings.domain_id);
  Pair pair(settings);
  EXPECT_TRUE(wait_until([&] {
    return peer.saw_writer("rt/arm_sdk", "unitree_hg::msg::dds_::LowCmd_") &&
           peer.saw_reader("rt/lowstate", "unitree_hg::msg::dds_::LowState_") &&
           peer.saw_writer("rt/lowstate", "unitree_hg::msg::dds_::LowState_") &&
           peer.saw_reader("rt/arm_sdk", "unitree_hg::msg::dds_::LowCmd_");
  }));
  // Never rt/lowcmd: it drives the legs too.
  for (const auto& seen : peer.writers_seen()) EXPECT_NE(seen.topic, "rt/lowcmd");
}

TEST(G1Link, LowStateRoundTripPreservesEveryFieldBitExactly) {
  auto engine = seeded("G1Link.LowStateRoundTripPreservesEveryFieldBitExactly", 1501);
  Pair pair(g1_settings(1));
  ASSERT_TRUE(wait_until([&] { return pair.matched(); }));
  for (int i = 0; i < 20; ++i) {
    g1::LowState sent = random_state(engine);
    if (i % 2 == 0) g1::seal(sent);  // odd ones keep a random crc: carried as set
    ASSERT_TRUE(pair.deliver(sent)) << "sample " << i;
    const g1::LowState got = *pair.lowstate.get();
    EXPECT_EQ(got.crc, sent.crc);
    EXPECT_EQ(g1::compute_crc(got), g1::compute_crc(sent));
    if (i % 2 == 0) EXPECT_EQ(g1::compute_crc(got), got.crc) << "a sealed CRC verifies at the receiver";
  }
  // A sealed, valid G1 state passes the receiver's checks.
  g1::LowState state;
  state.mode_machine = g1::kModeMachineG1_29DofRev10;
  state.tick = 42;
  g1::seal(state);
  ASSERT_TRUE(pair.deliver(state));
  EXPECT_EQ(g1::lowstate_problem(*pair.lowstate.get(), 5, "g1_29dof_rev_1_0"), std::nullopt);
}

TEST(G1Link, ArmSdkRoundTripPreservesEveryFieldBitExactly) {
  auto engine = seeded("G1Link.ArmSdkRoundTripPreservesEveryFieldBitExactly", 1502);
  Pair pair(g1_settings(2));
  ASSERT_TRUE(wait_until([&] { return pair.matched(); }));
  for (int i = 0; i < 20; ++i) {
    g1::LowCmd sent = random_command(engine);
    if (i % 2 == 0) g1::seal(sent);
    ASSERT_TRUE(pair.deliver(sent)) << "sample " << i;
    const g1::LowCmd got = *pair.arm_sdk.get();
    EXPECT_EQ(got.crc, sent.crc);
    if (i % 2 == 0) EXPECT_EQ(g1::compute_crc(got), got.crc) << "a sealed CRC verifies at the receiver";
  }
  // A typical arm_sdk command: weight 1, arms enabled.
  g1::LowCmd cmd;
  cmd.mode_machine = g1::kModeMachineG1_29DofRev10;
  for (std::size_t j = 0; j < g1::kArmJointCount; ++j) {
    for (const teleop::Arm arm : teleop::kArms) {
      g1::MotorCmd& m = cmd.motor_cmd[g1::arm_motor(arm, j)];
      m = g1::MotorCmd{g1::kMotorEnabled, 0.1F * static_cast<float>(j), 0.0F, 0.0F, 60.0F, 1.5F, 0};
    }
  }
  cmd.motor_cmd[g1::kWeightMotor].q = 1.0F;
  g1::seal(cmd);
  ASSERT_TRUE(pair.deliver(cmd));
  EXPECT_EQ(pair.arm_sdk.get()->motor_cmd[g1::kWeightMotor].q, 1.0F);
  EXPECT_EQ(g1::compute_crc(*pair.arm_sdk.get()), cmd.crc);
}

TEST(G1Link, StatisticsCountWhatWentThrough) {
  auto engine = seeded("G1Link.StatisticsCountWhatWentThrough", 1503);
  Pair pair(g1_settings(3));
  EXPECT_EQ(pair.command->statistics().published, 0u);
  EXPECT_EQ(pair.robot->statistics().received, 0u);
  ASSERT_TRUE(wait_until([&] { return pair.matched(); }));
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    pair.robot->publish_lowstate(random_state(engine));
    pair.command->publish_arm_sdk(random_command(engine));
  }
  EXPECT_EQ(pair.robot->statistics().published, static_cast<std::uint64_t>(n));
  EXPECT_EQ(pair.command->statistics().published, static_cast<std::uint64_t>(n));
  // Best effort may drop some; received counts exactly the callbacks made.
  ASSERT_TRUE(wait_until([&] { return pair.lowstate_calls.load() > 0 && pair.arm_sdk_calls.load() > 0; }));
  g1::LowState last = random_state(engine);
  ASSERT_TRUE(pair.deliver(last));
  EXPECT_TRUE(wait_until([&] {
    return pair.command->statistics().received == static_cast<std::uint64_t>(pair.lowstate_calls.load()) &&
           pair.robot->statistics().received == static_cast<std::uint64_t>(pair.arm_sdk_calls.load());
  }));
  EXPECT_LE(pair.robot->statistics().received, pair.command->statistics().published);
}

TEST(G1Link, MatchesReliableAndBestEffortWritersOfPlainGeneratedTypes) {
  const DdsSettings settings = g1_settings(4);
  testing::RawPeer peer(settings.domain_id);
  Pair pair(settings);
  // Reliable writer (ROS 2 default QoS, no Deadline) of a plain LowState_.
  testing::fdds::DataWriter* reliable = peer.writer<LowState_PubSubType>("/lowstate");
  ASSERT_NE(reliable, nullptr);
  // A best-effort writer, as a sensor-data publisher offers.
  testing::fdds::DataWriterQos best_effort_qos = reliable->get_qos();
  best_effort_qos.reliability().kind = testing::fdds::BEST_EFFORT_RELIABILITY_QOS;
  testing::fdds::Topic* topic = reliable->get_topic();
  testing::fdds::Publisher* publisher =
      topic->get_participant()->create_publisher(testing::fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  testing::fdds::DataWriter* best_effort = publisher->create_datawriter(topic, best_effort_qos);
  ASSERT_NE(best_effort, nullptr);
  ASSERT_TRUE(wait_until([&] { return pair.command->statistics().matched_writers == 3; }))
      << "robot link + reliable + best-effort writers";

  for (testing::fdds::DataWriter* writer : {reliable, best_effort}) {
    g1::LowState expected;
    expected.mode_machine = g1::kModeMachineG1_29DofRev10;
    expected.tick = writer == reliable ? 7U : 8U;
    expected.motor_state[16].q = 0.25F;
    g1::seal(expected);
    LowState_ msg;
    msg.mode_machine(expected.mode_machine);
    msg.tick(expected.tick);
    msg.imu_state().quaternion({1.0F, 0.0F, 0.0F, 0.0F});
    msg.motor_state()[16].q(0.25F);
    msg.crc(expected.crc);
    EXPECT_TRUE(wait_until([&] {
      if (pair.lowstate.with([&](std::optional<g1::LowState>& v) { return v && same_bits(*v, expected); })) {
        return true;
      }
      writer->write(&msg);
      return false;
    })) << (writer == reliable ? "reliable" : "best effort");
    EXPECT_EQ(g1::lowstate_problem(*pair.lowstate.get(), 5, "g1_29dof_rev_1_0"), std::nullopt);
  }

  // And the arm_sdk writer reaches a plain reliable reader.
  testing::fdds::DataReader* reader = peer.reader<LowCmd_PubSubType>("/arm_sdk");
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(wait_until([&] { return pair.command->statistics().matched_readers == 2; }));
  g1::LowCmd cmd;
  cmd.motor_cmd[g1::kWeightMotor].q = 0.5F;
  g1::seal(cmd);
  LowCmd_ got;
  EXPECT_TRUE(wait_until([&] {
    pair.command->publish_arm_sdk(cmd);
    return testing::take_latest(reader, got);
  }));
  EXPECT_EQ(got.motor_cmd()[g1::kWeightMotor].q(), 0.5F);
  EXPECT_EQ(got.crc(), cmd.crc);
}

TEST(G1Link, DestructionWhileDataFlowsIsClean) {
  auto engine = seeded("G1Link.DestructionWhileDataFlowsIsClean", 1505);
  const DdsSettings settings = g1_settings(5);
  const g1::LowState state = random_state(engine);
  const g1::LowCmd cmd = random_command(engine);
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    std::atomic<bool> destroyed{false};
    std::atomic<int> received{0};
    std::atomic<int> late{0};
    auto on_state = [&](const g1::LowState&, double) {
      if (destroyed.load()) late.fetch_add(1);
      received.fetch_add(1);
    };
    auto on_cmd = [&](const g1::LowCmd&, double) {
      if (destroyed.load()) late.fetch_add(1);
      received.fetch_add(1);
    };
    auto command = G1CommandLink::create(settings, G1CommandCallbacks{on_state});
    auto robot = G1RobotLink::create(settings, G1RobotCallbacks{on_cmd});
    ASSERT_TRUE(command && robot);
    std::unique_ptr<G1CommandLink> c = std::move(command).value();
    std::unique_ptr<G1RobotLink> r = std::move(robot).value();

    // The survivor keeps publishing from its own thread while the other end goes.
    const bool robot_survives = round % 2 == 0;
    std::atomic<bool> stop{false};
    std::atomic<std::uint64_t> sent{0};
    std::thread publisher([&] {
      while (!stop.load()) {
        if (robot_survives) {
          r->publish_lowstate(state);
        } else {
          c->publish_arm_sdk(cmd);
        }
        sent.fetch_add(1);
        std::this_thread::yield();
      }
    });
    EXPECT_TRUE(wait_until([&] { return received.load() >= 20; }));
    if (robot_survives) {
      c.reset();  // the receiver of rt/lowstate goes while samples arrive
    } else {
      r.reset();
    }
    destroyed.store(true);
    const std::uint64_t at_destruction = sent.load();
    EXPECT_TRUE(wait_until([&] { return sent.load() > at_destruction + 100; }));
    stop.store(true);
    publisher.join();
    EXPECT_EQ(late.load(), 0) << "a callback ran after its link's destructor returned";
  }
}

TEST(G1Link, CreateRefusesAnInvalidDomain) {
  DdsSettings settings = g1_settings(6);
  settings.domain_id = 300;
  auto command = G1CommandLink::create(settings, {});
  ASSERT_FALSE(command);
  EXPECT_FALSE(command.error().message.empty());
  auto robot = G1RobotLink::create(settings, {});
  EXPECT_FALSE(robot);
}

}  // namespace
}  // namespace lapsurgie::devices::dds
