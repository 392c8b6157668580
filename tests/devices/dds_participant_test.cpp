// What another DDS participant sees of ours: ROS 2 type and topic names, one
// participant per domain shared by every link, deleted with its last user.
#include <gtest/gtest.h>

#include <set>

#include "crtk_msgs/msg/OperatingStatePubSubTypes.h"
#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie_msgs/msg/ConsoleStatePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "sensor_msgs/msg/JoyPubSubTypes.h"

namespace lapsurgie::devices::dds {
namespace {

using testing::RawPeer;
using testing::settings_for;
using testing::wait_until;

constexpr const char* kPoseStamped = "geometry_msgs::msg::dds_::PoseStamped_";
constexpr const char* kJointState = "sensor_msgs::msg::dds_::JointState_";
constexpr const char* kJoy = "sensor_msgs::msg::dds_::Joy_";
constexpr const char* kOperatingState = "crtk_msgs::msg::dds_::OperatingState_";
constexpr const char* kConsoleState = "lapsurgie_msgs::msg::dds_::ConsoleState_";

TEST(DdsParticipant, GeneratedTypesCarryRos2Names) {
  EXPECT_EQ(geometry_msgs::msg::PoseStampedPubSubType().getName(), std::string(kPoseStamped));
  EXPECT_EQ(sensor_msgs::msg::JointStatePubSubType().getName(), std::string(kJointState));
  EXPECT_EQ(sensor_msgs::msg::JoyPubSubType().getName(), std::string(kJoy));
  EXPECT_EQ(crtk_msgs::msg::OperatingStatePubSubType().getName(), std::string(kOperatingState));
  EXPECT_EQ(lapsurgie_msgs::msg::ConsoleStatePubSubType().getName(), std::string(kConsoleState));
}

TEST(DdsParticipant, PeerSeesRos2TopicAndTypeNamesFromOneSharedParticipant) {
  const DdsSettings settings = settings_for(20);
  auto link = RobotLink::create(settings, {});
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;
  auto master = make_dvrk_master(settings);
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start({}));
  RawPeer peer(settings.domain_id);  // like `ros2 topic list -t` on the domain

  const std::vector<std::pair<std::string, std::string>> writers{
      {"rt/lapsurgie/left/servo_cp", kPoseStamped},
      {"rt/lapsurgie/right/jaw/servo_jp", kJointState},
      {"rt/lapsurgie/left/tool/setpoint_cp", kPoseStamped},
      {"rt/lapsurgie/console/state", kConsoleState},
      {"rt/lapsurgie/right/measured_cp", kPoseStamped},
      {"rt/lapsurgie/left/measured_js", kJointState},
      {"rt/lapsurgie/left/jaw/measured_js", kJointState},
      {"rt/lapsurgie/right/tool/measured_cp", kPoseStamped},
      {"rt/lapsurgie/robot/operating_state", kOperatingState},
  };
  const std::vector<std::pair<std::string, std::string>> readers{
      {"rt/lapsurgie/left/measured_cp", kPoseStamped},
      {"rt/lapsurgie/robot/operating_state", kOperatingState},
      {"rt/lapsurgie/right/servo_cp", kPoseStamped},
      {"rt/lapsurgie/left/jaw/servo_jp", kJointState},
      {"rt/lapsurgie/console/state", kConsoleState},
      {"rt/MTML/measured_cp", kPoseStamped},
      {"rt/MTMR/gripper/measured_js", kJointState},
      {"rt/console/clutch", kJoy},
      {"rt/console/operator_present", kJoy},
      {"rt/console/camera", kJoy},
  };
  for (const auto& [topic, type] : writers) {
    EXPECT_TRUE(wait_until([&] { return peer.saw_writer(topic, type); })) << topic << " " << type;
  }
  for (const auto& [topic, type] : readers) {
    EXPECT_TRUE(wait_until([&] { return peer.saw_reader(topic, type); })) << topic << " " << type;
  }
  // Every endpoint of the three objects lives in one participant.
  std::set<std::string> participants;
  for (const auto& e : peer.writers_seen()) participants.insert(e.participant);
  for (const auto& e : peer.readers_seen()) participants.insert(e.participant);
  EXPECT_EQ(participants.size(), 1u);
  EXPECT_EQ(peer.participants_alive().size(), 1u);
}

TEST(DdsParticipant, DeletedWithItsLastUserAndCreatedAnew) {
  const DdsSettings settings = settings_for(21);
  RawPeer peer(settings.domain_id);
  auto link = RobotLink::create(settings, {});
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;
  ASSERT_TRUE(wait_until([&] { return peer.participants_alive().size() == 1; }));
  const std::string first = peer.participants_alive().front();

  link.value().reset();
  // Still in use by the patient side: its endpoints keep working.
  EXPECT_TRUE(wait_until([&] { return peer.saw_writer("rt/lapsurgie/left/measured_cp", kPoseStamped); }));
  patient.value().reset();
  // The last user gone, the participant announces its end.
  ASSERT_TRUE(wait_until([&] { return peer.participants_alive().empty(); }));

  auto again = RobotLink::create(settings, {});
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_TRUE(wait_until([&] { return peer.participants_alive().size() == 1; }));
  EXPECT_NE(peer.participants_alive().front(), first);
}

TEST(DdsParticipant, RefusesSecondUserWithOtherTransport) {
  const DdsSettings settings = settings_for(22);
  auto link = RobotLink::create(settings, {});
  ASSERT_TRUE(link) << link.error().message;
  DdsSettings other = settings;
  other.loopback_only = false;
  auto patient = PatientSideLink::create(other, {});
  ASSERT_FALSE(patient);
  EXPECT_NE(patient.error().message.find("already open"), std::string::npos) << patient.error().message;
}

TEST(DdsParticipant, CreateRefusesInvalidSettings) {
  DdsSettings settings = settings_for(23);
  settings.topic_prefix = "no_slash";
  EXPECT_FALSE(RobotLink::create(settings, {}));
  EXPECT_FALSE(PatientSideLink::create(settings, {}));
  EXPECT_FALSE(make_dvrk_master(settings));
}

}  // namespace
}  // namespace lapsurgie::devices::dds
