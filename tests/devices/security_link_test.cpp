// DDS-Security on the robot link over real Fast DDS on loopback (docs/security.md):
// the console and robot enclaves of one keystore talk; a plain participant,
// one certified by a foreign CA, and the dvrk enclave publishing servo_cp
// get nothing and move nothing. Each negative check has a positive control
// in the same window (a permitted peer sees and does what the rogue cannot).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "dds/security_qos.hpp"
#include "dds_test_support.hpp"
#include "fake_dvrk.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/devices/dds/dvrk_master.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/devices/security/keystore.hpp"

namespace lapsurgie::devices::dds {
namespace {

using testing::FakeDvrk;
using testing::Locked;
using testing::RawPeer;
using testing::Recorder;
using testing::settings_for;
using testing::wait_until;
using teleop::Arm;

/// Two keystores made once per test binary: ours and a foreign one (another CA).
struct Keystores {
  std::filesystem::path root;
  std::string ours, foreign;
  Keystores() {
    std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-security-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    root = pattern;
    ours = (root / "ours").string();
    foreign = (root / "foreign").string();
    for (const std::string& dir : {ours, foreign}) {
      if (auto made = security::init_keystore(dir); !made) throw std::runtime_error(made.error().message);
    }
  }
  ~Keystores() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
};
const Keystores& keystores() {
  static const Keystores instance;
  return instance;
}

DdsSettings secured(DdsSettings settings, const std::string& keystore, const std::string& enclave) {
  settings.security_keystore = keystore;
  settings.security_enclave = enclave;
  return settings;
}

eprosima::fastrtps::rtps::PropertyPolicy properties(const std::string& keystore, const std::string& enclave) {
  auto policy = security_properties(keystore, enclave);
  if (!policy) throw std::runtime_error(policy.error().message);
  return std::move(policy).value();
}

geometry_msgs::msg::PoseStamped base_pose(double x) {
  geometry_msgs::msg::PoseStamped msg = FakeDvrk::pose_msg(x, {0.0, 0.0, 0.0, 1.0}, 1'700'000'000, 0);
  msg.header().frame_id("base");
  return msg;
}

CommandFrame command_frame() {
  CommandFrame frame;
  for (ArmCommand& arm : frame.arms) {
    arm.published = true;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.3, 0.0, 0.9);
    arm.base_T_ee = FramePose::from(pose);
    arm.base_T_tt = FramePose::from(pose);
    arm.jaw = 0.2;
  }
  return frame;
}

/// Whether `peer` discovered a lapsurgie endpoint of anyone but the rogues.
bool saw_a_lapsurgie_endpoint(RawPeer& peer, const std::vector<std::string>& rogues) {
  for (const auto& all : {peer.writers_seen(), peer.readers_seen()}) {
    for (const auto& e : all) {
      const bool rogue = std::find(rogues.begin(), rogues.end(), e.participant) != rogues.end();
      if (!rogue && e.topic.rfind("rt/lapsurgie/", 0) == 0) return true;
    }
  }
  return false;
}

int matched(eprosima::fastdds::dds::DataWriter* writer) {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

/// The secured console and patient side of one keystore, and what the patient side got.
struct SecuredPair {
  explicit SecuredPair(const DdsSettings& base)
      : console_settings(secured(base, keystores().ours, "console")),
        robot_settings(secured(base, keystores().ours, "robot")) {
    PatientSideCallbacks callbacks;
    callbacks.on_servo_cp = [this](Arm arm, const ServoCommand& c) {
      servo.with([&](auto& all) { all.push_back({arm, c.pose.position.x()}); });
    };
    auto made_patient = PatientSideLink::create(robot_settings, callbacks);
    if (!made_patient) throw std::runtime_error(made_patient.error().message);
    patient = std::move(made_patient).value();
    auto made_console = RobotLink::create(console_settings, {});
    if (!made_console) throw std::runtime_error(made_console.error().message);
    console = std::move(made_console).value();
  }
  bool got_servo_x(double x) {
    return servo.with([&](auto& all) {
      for (const auto& [arm, got] : all) {
        if (got == x) return true;
      }
      return false;
    });
  }
  DdsSettings console_settings, robot_settings;
  Locked<std::vector<std::pair<Arm, double>>> servo;
  std::unique_ptr<PatientSideLink> patient;
  std::unique_ptr<RobotLink> console;
};

TEST(SecureLink, TheConsoleAndRobotEnclavesExchangeCommands) {
  SecuredPair pair(settings_for(65));
  const CommandFrame frame = command_frame();
  EXPECT_TRUE(wait_until([&] {
    pair.console->publish_commands(frame);
    return pair.got_servo_x(0.3);
  }, std::chrono::milliseconds(15000)));
}

// A rogue without credentials, or with credentials of another CA: it sees no
// lapsurgie endpoint, its servo_cp writer matches nobody and nothing it writes
// reaches the robot, and it reads none of the console's tool/setpoint_cp,
// while the console's commands arrive in the same window. `writing` and
// `reading` may be one participant.
void expect_rogue_gets_nothing(SecuredPair& pair, RawPeer& writing, RawPeer& reading) {
  const TopicNames names = topic_names(pair.robot_settings);
  auto* rogue_servo = writing.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.servo_cp[0]);
  ASSERT_NE(rogue_servo, nullptr);
  auto* rogue_reader = reading.reader<geometry_msgs::msg::PoseStampedPubSubType>(names.tool_setpoint_cp[0]);
  ASSERT_NE(rogue_reader, nullptr);
  const CommandFrame frame = command_frame();
  auto forged = base_pose(0.55);
  // The positive control: the console's commands arrive while the rogue writes.
  ASSERT_TRUE(wait_until([&] {
    pair.console->publish_commands(frame);
    rogue_servo->write(&forged);
    return pair.got_servo_x(0.3);
  }, std::chrono::milliseconds(15000)));
  // Then two more seconds of both writing: the rogue never gets in.
  wait_until([&] {
    pair.console->publish_commands(frame);
    rogue_servo->write(&forged);
    return false;
  }, std::chrono::milliseconds(2000));
  EXPECT_FALSE(pair.got_servo_x(0.55)) << "a rogue's servo_cp reached the robot";
  EXPECT_EQ(matched(rogue_servo), 0);
  geometry_msgs::msg::PoseStamped read;
  EXPECT_FALSE(testing::take_latest(rogue_reader, read)) << "a rogue read the console's tool/setpoint_cp";
  const std::vector<std::string> rogues{writing.own_prefix(), reading.own_prefix()};
  EXPECT_FALSE(saw_a_lapsurgie_endpoint(writing, rogues)) << "a rogue discovered a lapsurgie endpoint";
  EXPECT_FALSE(saw_a_lapsurgie_endpoint(reading, rogues)) << "a rogue discovered a lapsurgie endpoint";
}

TEST(SecureLink, AParticipantWithoutCredentialsSeesNothingAndMovesNothing) {
  SecuredPair pair(settings_for(66));
  RawPeer rogue(pair.robot_settings.domain_id);
  expect_rogue_gets_nothing(pair, rogue, rogue);
}

TEST(SecureLink, AParticipantOfAForeignCaSeesNothingAndMovesNothing) {
  SecuredPair pair(settings_for(67));
  // The foreign keystore's own enclaves: valid identities, another CA; its
  // console may write servo_cp and its robot read tool/setpoint_cp.
  RawPeer writing(pair.robot_settings.domain_id, properties(keystores().foreign, "console"));
  RawPeer reading(pair.robot_settings.domain_id, properties(keystores().foreign, "robot"));
  expect_rogue_gets_nothing(pair, writing, reading);
}

TEST(SecureLink, TheDvrkEnclaveMayPublishTheMasterButNotServoCp) {
  const DdsSettings base = settings_for(68);
  SecuredPair pair(base);
  Recorder rec;
  auto master = make_dvrk_master(pair.console_settings, rec.on_rejected());
  ASSERT_TRUE(master) << master.error().message;
  ASSERT_TRUE((*master)->start(rec.sink()));
  RawPeer dvrk(base.domain_id, properties(keystores().ours, "dvrk"));
  const TopicNames names = topic_names(base);
  // Denied by its own permissions (Fast DDS refuses to create the writer) …
  EXPECT_EQ(dvrk.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.servo_cp[0]), nullptr);
  EXPECT_EQ(dvrk.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.measured_cp[0]), nullptr);
  // … while what it is for works: the console receives its master pose.
  auto* pose = dvrk.writer<geometry_msgs::msg::PoseStampedPubSubType>(names.master_measured_cp[0]);
  ASSERT_NE(pose, nullptr);
  auto msg = FakeDvrk::pose_msg(0.01, {0.0, 0.0, 0.0, 1.0}, 1'700'000'000, 0);
  EXPECT_TRUE(wait_until([&] {
    pose->write(&msg);
    return rec.samples.with([](auto& all) { return !all.empty(); });
  }, std::chrono::milliseconds(15000)));
  (*master)->stop();
}

TEST(SecureLink, AnIncompleteEnclaveIsRefusedWithTheFile) {
  DdsSettings settings = secured(settings_for(69), keystores().ours, "nobody");
  auto link = RobotLink::create(settings, {});
  ASSERT_FALSE(link);
  EXPECT_NE(link.error().message.find("nobody"), std::string::npos) << link.error().message;
}

}  // namespace
}  // namespace lapsurgie::devices::dds
