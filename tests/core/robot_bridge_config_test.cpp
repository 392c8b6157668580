// The bridge's configuration file: the shipped defaults, overrides, and
// refusals naming the file, the key and the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"

namespace lapsurgie::robot {
namespace {

Expected<G1BridgeConfig> parse(const std::string& text) { return parse_bridge_config(text, "bridge.json", "/etc/x"); }

std::string refusal(const std::string& text) {
  auto parsed = parse(text);
  EXPECT_FALSE(parsed) << text;
  return parsed ? std::string() : parsed.error().message;
}

TEST(G1BridgeConfigFile, ShippedDefaultsAreTheDocumentedOnes) {
  const G1BridgeConfig& c = default_bridge_config();
  EXPECT_EQ(c.source, "shipped");
  EXPECT_TRUE(c.urdf.empty());
  EXPECT_EQ(c.rate_hz, 500.0);
  EXPECT_EQ(c.servo_timeout, 0.050);
  EXPECT_EQ(c.lowstate_timeout, 0.050);
  EXPECT_EQ(c.release_ramp, 2.0);
  EXPECT_NEAR(c.joint_limit_margin, math::deg_to_rad(3.0), 1e-12);
  EXPECT_NEAR(c.max_joint_speed, math::deg_to_rad(240.0), 1e-12);
  EXPECT_EQ(c.gains.wrist.kp, 40.0);
  EXPECT_EQ(c.gains.elbow.kd, 3.0);
  for (teleop::Arm arm : teleop::kArms) {
    EXPECT_TRUE(c.mount(arm).translation().isApprox(Eigen::Vector3d(0.14, 0, 0)));
    // The shaft (ee x) leaves the hand's palm side (wrist −z); the handle axis (ee z) runs along the hand.
    EXPECT_TRUE((c.mount(arm).linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_TRUE((c.mount(arm).linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  }
}

TEST(G1BridgeConfigFile, EveryKeyIsOptionalAndOverridesOnlyItself) {
  auto parsed = parse(R"({"robot_domain": 3, "mount": {"left": {"p": [0.1, 0, 0], "q": [0, 0, 0, 1]}},
                          "servo_timeout_ms": 80, "gains": {"wrist": {"kp": 20}}, "urdf": "g1.urdf"})");
  ASSERT_TRUE(parsed) << parsed.error().message;
  const G1BridgeConfig& c = parsed.value();
  EXPECT_EQ(c.source, "bridge.json");
  EXPECT_EQ(c.robot_domain, 3);
  EXPECT_EQ(c.console_domain, 0);
  EXPECT_TRUE(c.mount(teleop::Arm::left).isApprox(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0))));
  EXPECT_TRUE(c.mount(teleop::Arm::right).isApprox(default_bridge_config().mount(teleop::Arm::right)));
  EXPECT_EQ(c.servo_timeout, 0.080);
  EXPECT_EQ(c.gains.wrist.kp, 20.0);
  EXPECT_EQ(c.gains.wrist.kd, 1.5);
  EXPECT_EQ(c.urdf, std::filesystem::path("/etc/x/g1.urdf")) << "relative to the file's directory";
  EXPECT_TRUE(parse("{}")) << "an empty document is the shipped configuration";
}

TEST(G1BridgeConfigFile, SoftLimitsKeepTheArmsFromTheirSingularPoses) {
  const G1BridgeConfig& c = default_bridge_config();
  EXPECT_NEAR(c.soft_upper[3], math::deg_to_rad(75.0), 1e-12) << "the elbow short of straight (about 83°)";
  EXPECT_EQ(c.soft_lower[3], kNoLimit(-1));
  EXPECT_NEAR(c.soft_lower[5], math::deg_to_rad(-75.0), 1e-12);
  EXPECT_NEAR(c.soft_upper[1], math::deg_to_rad(80.0), 1e-12);
  auto parsed = parse(R"({"soft_limits_deg": {"wrist_yaw": [-30, null]}})");
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_NEAR(parsed.value().soft_lower[6], math::deg_to_rad(-30.0), 1e-12);
  EXPECT_EQ(parsed.value().soft_upper[6], kNoLimit(1));
  EXPECT_EQ(parsed.value().soft_upper[3], default_bridge_config().soft_upper[3]) << "other joints keep theirs";
  EXPECT_NE(refusal(R"({"soft_limits_deg": {"knee": [0, 1]}})").find("key 'soft_limits_deg.knee'"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"soft_limits_deg": {"elbow": [10, 5]}})").find("key 'soft_limits_deg.elbow'"),
            std::string::npos);
}

TEST(G1BridgeConfigFile, TheBaseFrameIsOptionalAndAFrameName) {
  EXPECT_EQ(default_bridge_config().base_frame, "base");
  auto parsed = parse(R"({"base_frame": "pelvis"})");
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed.value().base_frame, "pelvis");
  for (const char* bad : {R"({"base_frame": "a/b"})", R"({"base_frame": ""})", R"({"base_frame": 3})",
                          R"({"base_frame": "1st"})"}) {
    EXPECT_NE(refusal(bad).find("bridge.json: key 'base_frame': must be a frame name"), std::string::npos)
        << bad << ": " << refusal(bad);
  }
}

TEST(G1BridgeConfigFile, RefusesWithTheFileTheKeyAndTheRule) {
  EXPECT_EQ(refusal(R"({"rate": 500})"), "bridge.json: key 'rate': is not a key of this object");
  EXPECT_NE(refusal(R"({"release_ramp_s": 1.0})").find("key 'release_ramp_s': must be a number in [2, 60] s"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"mount": {"left": {"p": [0, 0, 0], "q": [0, 0, 0, 2]}}})").find("key 'mount.left.q'"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"gains": {"wrist": {"kp": -1}}})").find("key 'gains.wrist.kp'"), std::string::npos);
  EXPECT_NE(refusal(R"({"robot_domain": 300})").find("key 'robot_domain'"), std::string::npos);
  EXPECT_NE(refusal(R"({"joint_at_limit_deg": 5, "joint_limit_margin_deg": 2})").find("joint_at_limit_deg"),
            std::string::npos);
  EXPECT_NE(refusal("not json").find("bridge.json"), std::string::npos);
}

}  // namespace
}  // namespace lapsurgie::robot
