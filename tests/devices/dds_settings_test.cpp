// DdsSettings: validation at the edge, topic names as interfaces.md spells them.
#include <gtest/gtest.h>

#include "lapsurgie/devices/dds/dds_settings.hpp"

namespace lapsurgie::devices::dds {
namespace {

TEST(DdsSettings, DefaultsAreValid) {
  const auto valid = validate(DdsSettings{});
  ASSERT_TRUE(valid) << valid.error().message;
  EXPECT_EQ(valid->domain_id, 0);
}

TEST(DdsSettings, RefusesDomainOutsideRtpsPortRange) {
  for (const int domain : {-1, 233, 1000}) {
    DdsSettings settings;
    settings.domain_id = domain;
    const auto valid = validate(settings);
    ASSERT_FALSE(valid) << domain;
    EXPECT_NE(valid.error().message.find("domain"), std::string::npos) << valid.error().message;
  }
  DdsSettings edge;
  edge.domain_id = 232;
  EXPECT_TRUE(validate(edge));
}

TEST(DdsSettings, RefusesPrefixThatIsNotAnAbsoluteRosName) {
  for (const char* prefix : {"", "lapsurgie", "/", "/lap//surgie", "/lapsurgie/", "/lap surgie",
                             "/9lives", "/lap-surgie"}) {
    DdsSettings settings;
    settings.topic_prefix = prefix;
    const auto valid = validate(settings);
    ASSERT_FALSE(valid) << '"' << prefix << '"';
    EXPECT_NE(valid.error().message.find("prefix"), std::string::npos) << valid.error().message;
  }
  DdsSettings nested;
  nested.topic_prefix = "/lab_2/lapsurgie";
  EXPECT_TRUE(validate(nested));
}

TEST(DdsSettings, RefusesBadArmMasterAndNamespaceNames) {
  DdsSettings arm;
  arm.arm_names[1] = "/right";
  EXPECT_FALSE(validate(arm));
  DdsSettings same;
  same.arm_names = {"left", "left"};
  EXPECT_FALSE(validate(same));
  DdsSettings master;
  master.master_names[0] = "";
  EXPECT_FALSE(validate(master));
  DdsSettings console;
  console.console_namespace = "console";
  EXPECT_FALSE(validate(console));
}

TEST(DdsSettings, RefusesDeadlinesTheLinkCannotMeet) {
  DdsSettings zero;
  zero.measured_deadline = 0.0;
  EXPECT_FALSE(validate(zero));
  DdsSettings command;
  command.command_deadline = -0.05;
  EXPECT_FALSE(validate(command));
  // Below the patient side's offered 10 ms the watchdog would fire between samples on time.
  DdsSettings tight;
  tight.measured_deadline = 0.005;
  const auto valid = validate(tight);
  ASSERT_FALSE(valid);
  EXPECT_NE(valid.error().message.find("offers"), std::string::npos) << valid.error().message;
}

TEST(DdsSettings, DdsTopicNameAddsRtPrefix) {
  EXPECT_EQ(dds_topic_name("/MTML/measured_cp"), "rt/MTML/measured_cp");
}

TEST(DdsSettings, TopicNamesFollowInterfaces) {
  const TopicNames names = topic_names(DdsSettings{});
  EXPECT_EQ(names.master_measured_cp[0], "/MTML/measured_cp");
  EXPECT_EQ(names.master_measured_cp[1], "/MTMR/measured_cp");
  EXPECT_EQ(names.master_gripper[1], "/MTMR/gripper/measured_js");
  EXPECT_EQ(names.clutch, "/console/clutch");
  EXPECT_EQ(names.operator_present, "/console/operator_present");
  EXPECT_EQ(names.camera, "/console/camera");
  EXPECT_EQ(names.servo_cp[0], "/lapsurgie/left/servo_cp");
  EXPECT_EQ(names.jaw_servo_jp[1], "/lapsurgie/right/jaw/servo_jp");
  EXPECT_EQ(names.tool_setpoint_cp[0], "/lapsurgie/left/tool/setpoint_cp");
  EXPECT_EQ(names.console_state, "/lapsurgie/console/state");
  EXPECT_EQ(names.measured_cp[1], "/lapsurgie/right/measured_cp");
  EXPECT_EQ(names.measured_js[0], "/lapsurgie/left/measured_js");
  EXPECT_EQ(names.jaw_measured_js[0], "/lapsurgie/left/jaw/measured_js");
  EXPECT_EQ(names.tool_measured_cp[1], "/lapsurgie/right/tool/measured_cp");
  EXPECT_EQ(names.operating_state, "/lapsurgie/robot/operating_state");
}

TEST(DdsSettings, TopicNamesUseConfiguredNames) {
  DdsSettings settings;
  settings.topic_prefix = "/g1";
  settings.arm_names = {"arm_l", "arm_r"};
  settings.master_names = {"MTM_A", "MTM_B"};
  settings.console_namespace = "/footpedals";
  const TopicNames names = topic_names(settings);
  EXPECT_EQ(names.servo_cp[1], "/g1/arm_r/servo_cp");
  EXPECT_EQ(names.master_measured_cp[0], "/MTM_A/measured_cp");
  EXPECT_EQ(names.clutch, "/footpedals/clutch");
  EXPECT_EQ(names.operating_state, "/g1/robot/operating_state");
}

}  // namespace
}  // namespace lapsurgie::devices::dds
