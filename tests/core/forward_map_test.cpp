#include <gtest/gtest.h>

#include <cmath>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {
namespace {

using math::deg_to_rad;

TEST(ForwardMap, PaperArccosFormulasAgreeWithAbsoluteAngles) {
  const InstrumentProfile& profile = shipped_profile();
  auto engine = test::seeded_engine("PaperArccosFormulas", 20261214);
  for (int i = 0; i < 2000; ++i) {
    const test::Configuration c = test::random_configuration(profile, engine, deg_to_rad(80));
    const ForwardResult result = forward_map(profile, c.base_T_h1, c.base_p_rcm);
    ASSERT_TRUE(result.ok()) << result.error;
    // Law of cosines at handle 2 in the triangle handle 1, handle 2, port.
    const double n2 = (c.base_p_rcm - c.base_T_h1.translation()).norm();
    const double l0 = result.l0;
    const double cos_theta1 = (profile.l12 * profile.l12 + l0 * l0 - n2 * n2) / (2 * profile.l12 * l0);
    EXPECT_NEAR(std::abs(result.theta1), std::acos(std::clamp(cos_theta1, -1.0, 1.0)), 1e-7);
    // θ2: angle between the handle x axis and v = n1×(n1×n2)/|…| (the paper's form, sign-free).
    const Eigen::Vector3d n1 = c.base_T_h1.linear().col(2);
    const Eigen::Vector3d paper = n1.cross(n1.cross(c.base_p_rcm - c.base_T_h1.translation()));
    const Eigen::Vector3d v = -paper.normalized();  // the paper's vector points handle 1 → handle 2
    EXPECT_NEAR(std::abs(result.theta2),
                std::acos(std::clamp(v.dot(c.base_T_h1.linear().col(0)), -1.0, 1.0)), 1e-7);
    // And the signed angles are those the configuration was built with.
    EXPECT_NEAR(result.theta1, c.theta1, 1e-9);
    EXPECT_NEAR(result.theta2, c.theta2, 1e-9);
    EXPECT_NEAR(result.l0, c.l0, 1e-12);
  }
}

TEST(ForwardMap, TipPoseInsertionAndHandle2FollowTheDefinitions) {
  const InstrumentProfile& profile = shipped_profile();
  auto engine = test::seeded_engine("TipPoseInsertion", 7);
  for (int i = 0; i < 500; ++i) {
    const test::Configuration c = test::random_configuration(profile, engine, deg_to_rad(45));
    const ForwardResult result = forward_map(profile, c.base_T_h1, c.base_p_rcm);
    ASSERT_TRUE(result.ok());
    const Eigen::Isometry3d expected = test::tip_of(profile, c);
    EXPECT_LT((result.base_T_tt.translation() - expected.translation()).norm(), 1e-12);
    EXPECT_LT(math::rotation_distance(result.base_T_tt.linear(), expected.linear()), 1e-12);
    EXPECT_NEAR(result.insertion, (result.base_T_tt.translation() - c.base_p_rcm).norm(), 1e-12);
    EXPECT_NEAR((result.base_p_h2 - c.base_T_h1.translation()).norm(), profile.l12, 1e-12);
    EXPECT_TRUE(result.within_limits);
  }
}

TEST(ForwardMap, WithGearingOneTheTipIsParallelToHandle1) {
  InstrumentProfile profile = shipped_profile();
  profile.k = 1.0;
  auto engine = test::seeded_engine("GearingOne", 3);
  const test::Configuration c = test::random_configuration(profile, engine, deg_to_rad(40));
  const ForwardResult result = forward_map(profile, c.base_T_h1, c.base_p_rcm);
  ASSERT_TRUE(result.ok());
  EXPECT_LT(math::rotation_distance(result.base_T_tt.linear(), c.base_T_h1.linear()), 1e-12);
}

TEST(ForwardMap, ReportsAnglesBeyondTheLimit) {
  const InstrumentProfile& profile = shipped_profile();
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(50), 0.0, 0.3);
  const ForwardResult result = forward_map(profile, c.base_T_h1, c.base_p_rcm);
  ASSERT_TRUE(result.ok());
  EXPECT_FALSE(result.within_limits);
}

TEST(ForwardMap, TipBeforeThePortIsUnreachable) {
  const InstrumentProfile& profile = shipped_profile();
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.1, 0.1, profile.l1 + 0.01);
  const ForwardResult result = forward_map(profile, c.base_T_h1, c.base_p_rcm);
  EXPECT_EQ(result.status, Status::unreachable);
  EXPECT_NE(result.error.find("tip before the port"), std::string::npos) << result.error;
}

TEST(ForwardMap, PortOnTheHandleAxisIsUnreachable) {
  const InstrumentProfile& profile = shipped_profile();
  const Eigen::Isometry3d base_T_h1(Eigen::Translation3d(0, 0, 0.3));
  const ForwardResult result = forward_map(profile, base_T_h1, Eigen::Vector3d::Zero());
  EXPECT_EQ(result.status, Status::unreachable);
}

TEST(ForwardMap, NonFiniteInputIsInvalid) {
  const InstrumentProfile& profile = shipped_profile();
  Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();
  base_T_h1.translation().x() = std::nan("");
  EXPECT_EQ(forward_map(profile, base_T_h1, Eigen::Vector3d::Zero()).status, Status::invalid);
  EXPECT_EQ(forward_map(profile, Eigen::Isometry3d::Identity(),
                        Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0))
                .status,
            Status::invalid);
  Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
  sheared.linear()(0, 1) = 0.5;
  EXPECT_EQ(forward_map(profile, sheared, Eigen::Vector3d(0.1, 0, 0)).status, Status::invalid);
}

}  // namespace
}  // namespace lapsurgie::kinematics
