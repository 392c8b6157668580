// The session recorder's own DDS readers over real Fast DDS on loopback
// (docs/recording.md "Topics and the recorder"): a peer's measured state and
// a DDS master's topics, and the console's own servo_cp written by a real
// RobotLink on the same participant, land in the bag with their receive
// times, decode to the values sent, and their bytes are exactly what the
// type's PubSubType::serialize gives (the CDR on the wire); under
// DDS-Security a reader the permissions refuse is named, the rest records.
// Domains 230 and 231.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/devices/recording/recording_reader.hpp"
#include "lapsurgie/devices/security/keystore.hpp"
#include "lapsurgie/recording/bag_reader.hpp"
#include "dds/conversions.hpp"
#include "recording/message_codec.hpp"
#include "recording_test_support.hpp"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

namespace lapsurgie::devices::recording {
namespace {

using lapsurgie::recording::BagMessage;
using lapsurgie::recording::BagReader;
using teleop::Arm;
using testing::options_for;
using testing::start_recorder;
using testing::TempDir;

constexpr std::int64_t kStampBase = 1'766'000'010'000'000'000;

geometry_msgs::msg::PoseStamped measured(int k) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().stamp(dds::to_time_ns(kStampBase + k));
  msg.header().frame_id("base");
  msg.pose().position().x(0.001 * k);
  msg.pose().position().y(0.25);
  msg.pose().position().z(-0.5);
  msg.pose().orientation().z(0.6);
  msg.pose().orientation().w(0.8);
  return msg;
}

sensor_msgs::msg::Joy clutch(int k) {
  sensor_msgs::msg::Joy msg;
  msg.header().stamp(dds::to_time_ns(kStampBase + k));
  msg.buttons({k % 2});
  msg.axes({static_cast<float>(k)});
  return msg;
}

dds::CommandFrame command(int k) {
  dds::CommandFrame frame;
  frame.cycle = static_cast<std::uint64_t>(k + 1);
  dds::ArmCommand& left = frame.arms[0];
  left.published = true;
  left.fresh = true;
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();
  base_T_ee.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  base_T_ee.translation() = Eigen::Vector3d(0.3 + 0.0001 * k, 0.1, 0.9);
  left.base_T_ee = dds::FramePose::from(base_T_ee);
  left.base_T_tt = dds::FramePose::from(base_T_ee);
  left.jaw = 0.2;
  left.master_stamp_ns = kStampBase + k;
  return frame;
}

std::map<std::string, std::vector<BagMessage>> bag_messages(const std::filesystem::path& dir) {
  auto reader = BagReader::open(dir);
  if (!reader) throw std::runtime_error(reader.error().message);
  std::map<std::string, std::vector<BagMessage>> by_topic;
  auto read = (*reader)->for_each({}, [&](const BagMessage& m) {
    BagMessage copy = m;
    copy.topic = nullptr;
    by_topic[m.topic->name].push_back(std::move(copy));
    return true;
  });
  if (!read) throw std::runtime_error(read.error().message);
  return by_topic;
}

TEST(SessionRecorderDds, PeerAndConsoleTopicsAreRecordedAsOnTheWire) {
  TempDir tmp;
  auto ring = std::make_unique<teleop::TeleopLoopThread::Telemetry>();
  RecorderOptions options = options_for(tmp.path() / "bag", 230);
  options.master_on_dds = true;
  const dds::TopicNames names = dds::topic_names(options.dds);
  auto recorder = start_recorder(options, *ring);
  EXPECT_TRUE(recorder->status().topics_not_recorded.empty());
  auto link = dds::RobotLink::create(options.dds, {});
  ASSERT_TRUE(link) << link.error().message;
  dds::testing::RawPeer peer(options.dds.domain_id);
  auto* measured_writer = peer.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.measured_cp[0]);
  auto* master_writer = peer.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.master_measured_cp[1]);
  auto* clutch_writer = peer.writer<sensor_msgs::msg::JoyPubSubType>(names.clutch);
  ASSERT_NE(measured_writer, nullptr);
  ASSERT_NE(master_writer, nullptr);
  ASSERT_NE(clutch_writer, nullptr);

  const std::vector<std::string> watched{names.servo_cp[0], names.measured_cp[0], names.master_measured_cp[1],
                                         names.clutch};
  int k = 0;
  const std::int64_t first_send_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::system_clock::now().time_since_epoch())
                                         .count();
  const bool all_seen = dds::testing::wait_until([&] {
    for (int i = 0; i < 4; ++i, ++k) {
      (*link)->publish_commands(command(k));
      auto pose = measured(k);
      measured_writer->write(&pose);
      auto master = measured(100000 + k);
      master_writer->write(&master);
      auto joy = clutch(k);
      clutch_writer->write(&joy);
    }
    const RecorderStatus status = recorder->status();
    for (const std::string& topic : watched) {
      auto it = status.per_topic.find(topic);
      if (it == status.per_topic.end() || it->second < 5) return false;
    }
    return true;
  }, std::chrono::milliseconds(20000));
  link.value().reset();
  recorder->stop();
  ASSERT_TRUE(all_seen) << "after " << k << " rounds";
  const std::int64_t stopped_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::system_clock::now().time_since_epoch())
                                      .count();

  const auto bag = bag_messages(tmp.path() / "bag");
  // The peer's measured_cp: decoded values and wire bytes of the message sent.
  for (const BagMessage& m : bag.at(names.measured_cp[0])) {
    geometry_msgs::msg::PoseStamped msg;
    ASSERT_TRUE(from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(m.data, msg));
    const std::int64_t n = dds::to_nanoseconds(msg.header().stamp()) - kStampBase;
    ASSERT_GE(n, 0);
    ASSERT_LT(n, k);
    const auto sent = measured(static_cast<int>(n));
    EXPECT_EQ(msg.pose().position().x(), sent.pose().position().x());
    EXPECT_EQ(msg.header().frame_id(), "base");
    EXPECT_EQ(m.data, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(sent));
    EXPECT_GE(m.timestamp_ns, first_send_ns);
    EXPECT_LE(m.timestamp_ns, stopped_ns);
  }
  for (const BagMessage& m : bag.at(names.master_measured_cp[1])) {
    geometry_msgs::msg::PoseStamped msg;
    ASSERT_TRUE(from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(m.data, msg));
    const std::int64_t n = dds::to_nanoseconds(msg.header().stamp()) - kStampBase;
    EXPECT_EQ(m.data, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(measured(static_cast<int>(n))));
  }
  for (const BagMessage& m : bag.at(names.clutch)) {
    sensor_msgs::msg::Joy msg;
    ASSERT_TRUE(from_cdr<sensor_msgs::msg::JoyPubSubType>(m.data, msg));
    const std::int64_t n = dds::to_nanoseconds(msg.header().stamp()) - kStampBase;
    ASSERT_EQ(msg.buttons().size(), 1u);
    EXPECT_EQ(msg.buttons()[0], n % 2);
    EXPECT_EQ(m.data, to_cdr<sensor_msgs::msg::JoyPubSubType>(clutch(static_cast<int>(n))));
  }
  // The console's own servo_cp (a RobotLink on the recorder's participant):
  // as read_recording gives it, and the stored bytes are canonical CDR.
  for (const BagMessage& m : bag.at(names.servo_cp[0])) {
    geometry_msgs::msg::PoseStamped msg;
    ASSERT_TRUE(from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(m.data, msg));
    EXPECT_EQ(m.data, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(msg));
  }
  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  ASSERT_EQ(recording->commands.size(), bag.at(names.servo_cp[0]).size());
  for (const RecordedCommand& c : recording->commands) {
    EXPECT_EQ(c.arm, Arm::left);
    const std::int64_t n = c.stamp_ns - kStampBase;
    ASSERT_GE(n, 0);
    ASSERT_LT(n, k);
    const Eigen::Isometry3d want = command(static_cast<int>(n)).arms[0].base_T_ee.isometry();
    EXPECT_NEAR(c.position.x(), want.translation().x(), 1e-15);
    const Eigen::Quaterniond q(want.linear());
    EXPECT_NEAR(std::abs(c.quaternion_xyzw.dot(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()))), 1.0, 1e-12);
    EXPECT_GE(c.wall_ns, first_send_ns);
  }
  // Every topic has its ROS type in the bag.
  auto reader = BagReader::open(tmp.path() / "bag");
  ASSERT_TRUE(reader);
  std::map<std::string, std::string> types;
  for (const auto& topic : (*reader)->topics()) types[topic.name] = topic.type;
  EXPECT_EQ(types.at(names.servo_cp[0]), "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(types.at(names.jaw_servo_jp[0]), "sensor_msgs/msg/JointState");
  EXPECT_EQ(types.at(names.clutch), "sensor_msgs/msg/Joy");
  EXPECT_EQ(types.at(names.teleop_enable), "std_msgs/msg/Bool");
  EXPECT_EQ(types.at(names.console_state), "lapsurgie_msgs/msg/ConsoleState");
  EXPECT_EQ(types.at("/lapsurgie/task/event"), "lapsurgie_msgs/msg/TaskEvent");
  EXPECT_EQ(types.at("/lapsurgie/console/telemetry"), "lapsurgie_msgs/msg/LoopTelemetry");
}

TEST(SessionRecorderSecurity, ReadersThePermissionsRefuseAreNamedAndTheRestRecords) {
  TempDir tmp;
  const std::string keystore = (tmp.path() / "keystore").string();
  auto made = security::init_keystore(keystore);
  ASSERT_TRUE(made) << made.error().message;
  auto ring = std::make_unique<teleop::TeleopLoopThread::Telemetry>();
  RecorderOptions options = options_for(tmp.path() / "bag", 231);
  options.dds.security_keystore = keystore;
  // The robot's enclave: it may read the console's commands but not its
  // own measured state (the console's enclave may read both: docs/security.md).
  options.dds.security_enclave = "robot";
  const dds::TopicNames names = dds::topic_names(options.dds);
  auto recorder = start_recorder(options, *ring);
  std::mt19937_64 rng(1);
  ring->push(testing::distinctive_record(1, rng));
  const RecorderStatus status = recorder->status();
  recorder->stop();
  // A reader the permissions refuse is named with its topic.
  const auto& refused = status.topics_not_recorded;
  const bool measured_named = std::any_of(refused.begin(), refused.end(), [&](const std::string& why) {
    return why.rfind(names.measured_cp[0] + ": ", 0) == 0;
  });
  EXPECT_TRUE(measured_named) << ::testing::PrintToString(refused);
  // What it may read is recorded: the console's commands, the telemetry.
  for (const std::string& why : refused) EXPECT_EQ(why.find(names.servo_cp[0] + ":"), std::string::npos) << why;
  auto reader = BagReader::open(tmp.path() / "bag");
  ASSERT_TRUE(reader) << reader.error().message;
  std::set<std::string> topics;
  for (const auto& topic : (*reader)->topics()) topics.insert(topic.name);
  EXPECT_EQ(topics.count(names.servo_cp[0]), 1u);
  EXPECT_EQ(topics.count(names.measured_cp[0]), 0u);
  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_EQ(recording->cycles.size(), 1u);
}

}  // namespace
}  // namespace lapsurgie::devices::recording
