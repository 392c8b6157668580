#include <gtest/gtest.h>

#include <cmath>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {
namespace {

using math::deg_to_rad;
using math::rotation_distance;

double position_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

TEST(InverseMap, RoundTripOnTenThousandRandomInLimitPoses) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  auto engine = test::seeded_engine("RoundTrip", 42);
  for (int i = 0; i < 10000; ++i) {
    const test::Configuration c =
        test::random_configuration(profile, engine, profile.theta_max * 0.999);
    const ForwardResult forward = forward_map(profile, c.base_T_h1, c.base_p_rcm);
    ASSERT_TRUE(forward.ok()) << forward.error;
    const InverseResult inverse = map.solve(forward.base_T_tt, c.base_p_rcm);
    ASSERT_EQ(inverse.status, Status::ok) << "sample " << i << ": " << inverse.error;
    ASSERT_TRUE(inverse.has_pose());
    EXPECT_LT(position_distance(*inverse.base_T_h1, c.base_T_h1), 1e-9) << "sample " << i;
    EXPECT_LT(rotation_distance(inverse.base_T_h1->linear(), c.base_T_h1.linear()), 1e-9);
    EXPECT_NEAR(inverse.theta1, c.theta1, 1e-9);
    EXPECT_NEAR(inverse.theta2, c.theta2, 1e-9);
    EXPECT_NEAR(inverse.insertion, profile.l1 - c.l0, 1e-9);
    EXPECT_LT(inverse.position_residual, 1e-9);
    EXPECT_LT(inverse.orientation_residual, 1e-9);
    EXPECT_FALSE(inverse.limit_active);
    EXPECT_EQ(inverse.iterations, 0);
    // The wrist pose is handle 1 moved by t_offset in the handle frame.
    const Eigen::Vector3d expected_ee = c.base_T_h1 * profile.t_offset;
    EXPECT_LT((inverse.base_T_ee->translation() - expected_ee).norm(), 1e-9);
  }
}

TEST(InverseMap, RoundTripHoldsForOtherGearingRatios) {
  for (double k : {1.0, 1.5, 3.0}) {
    InstrumentProfile profile = shipped_profile();
    profile.k = k;
    profile.theta_max = deg_to_rad(89.0 / k);
    const InverseMap map(profile);
    auto engine = test::seeded_engine("RoundTripGearing", 11);
    for (int i = 0; i < 500; ++i) {
      const test::Configuration c =
          test::random_configuration(profile, engine, std::min(profile.theta_max, 1.2) * 0.99);
      const ForwardResult forward = forward_map(profile, c.base_T_h1, c.base_p_rcm);
      const InverseResult inverse = map.solve(forward.base_T_tt, c.base_p_rcm);
      ASSERT_EQ(inverse.status, Status::ok) << "k " << k << ": " << inverse.error;
      EXPECT_LT(position_distance(*inverse.base_T_h1, c.base_T_h1), 1e-9) << "k " << k;
    }
  }
}

TEST(InverseMap, TipDeeperThanTheShaftAllowsIsUnreachable) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  for (double depth : {profile.l1, profile.l1 + 0.05}) {
    const Eigen::Isometry3d tip(Eigen::Translation3d(0, 0, -depth));
    const InverseResult result = map.solve(tip, Eigen::Vector3d::Zero());
    EXPECT_EQ(result.status, Status::unreachable) << depth;
    EXPECT_FALSE(result.has_pose());
    EXPECT_FALSE(result.error.empty());
  }
}

TEST(InverseMap, TipAtThePortIsInvalid) {
  const InverseMap map(shipped_profile());
  const Eigen::Vector3d rcm(0.01, -0.02, 0.1);
  const InverseResult result = map.solve(Eigen::Isometry3d(Eigen::Translation3d(rcm)), rcm);
  EXPECT_EQ(result.status, Status::invalid);
  EXPECT_NE(result.error.find("at the port"), std::string::npos);
  EXPECT_FALSE(result.has_pose());
}

TEST(InverseMap, Handle2BeyondTheShaftIsUnreachable) {
  // Insertion so deep that l0 cos θ1 ≤ l12 for the exact in-limit angles.
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  const double l0 = 0.06;  // l0 cos(40°) = 0.046 < l12 = 0.05
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(40), 0.2, l0);
  const InverseResult result = map.solve(test::tip_of(profile, c), c.base_p_rcm);
  EXPECT_EQ(result.status, Status::unreachable);
  EXPECT_NE(result.error.find("l0 cos(theta1) <= l12"), std::string::npos) << result.error;
  EXPECT_FALSE(result.has_pose());
}

TEST(InverseMap, NonFiniteOrNonRigidTargetsAreInvalid) {
  const InverseMap map(shipped_profile());
  Eigen::Isometry3d tip(Eigen::Translation3d(0, 0, -0.1));
  tip.translation().y() = std::nan("");
  EXPECT_EQ(map.solve(tip, Eigen::Vector3d::Zero()).status, Status::invalid);
  tip = Eigen::Translation3d(0, 0, -0.1);
  tip.linear() *= 2.0;  // what a non-unit quaternion would give
  EXPECT_EQ(map.solve(tip, Eigen::Vector3d::Zero()).status, Status::invalid);
  tip = Eigen::Translation3d(0, 0, -0.1);
  EXPECT_EQ(map.solve(tip, Eigen::Vector3d(std::nan(""), 0, 0)).status, Status::invalid);
}

// At |θ1| = 45° (k = 2) the X-Y-Z decomposition is at its gimbal edge: ψ and
// θ2 are coupled. The answer must still reproduce the target exactly and,
// just inside the edge, equal the configuration.
TEST(InverseMap, EulerDecompositionEdgeNearFortyFiveDegrees) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  auto engine = test::seeded_engine("EulerEdge", 45);
  for (int i = 0; i < 200; ++i) {
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    for (double offset : {0.0, 1e-12, 1e-9, 1e-7, 1e-5}) {
      const double theta1 = sign * (profile.theta_max - offset);
      std::uniform_real_distribution<double> theta2_range(-0.7, 0.7);
      const test::Configuration c = test::configuration_from_angles(
          profile, test::random_rotation(engine), Eigen::Vector3d(0.01, 0.02, -0.03), theta1,
          theta2_range(engine), 0.25);
      const Eigen::Isometry3d tip = test::tip_of(profile, c);
      const InverseResult result = map.solve(tip, c.base_p_rcm);
      ASSERT_EQ(result.status, Status::ok) << "offset " << offset << ": " << result.error;
      const ForwardResult check = forward_map(profile, *result.base_T_h1, c.base_p_rcm);
      EXPECT_LT(position_distance(check.base_T_tt, tip), 1e-9) << "offset " << offset;
      EXPECT_LT(rotation_distance(check.base_T_tt.linear(), tip.linear()), 1e-9);
      EXPECT_NEAR(std::abs(result.theta1), std::abs(theta1), 1e-6);
      if (offset >= 1e-5) {
        EXPECT_NEAR(result.theta2, c.theta2, 1e-6) << "offset " << offset;
      }
    }
  }
}

TEST(InverseMap, AtTheGimbalEdgeTheSeedChoosesTheta2) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), profile.theta_max, 0.3, 0.25);
  const InverseResult result = map.solve(test::tip_of(profile, c), c.base_p_rcm, c.base_T_h1);
  ASSERT_EQ(result.status, Status::ok) << result.error;
  EXPECT_NEAR(result.theta2, 0.3, 1e-9);
  EXPECT_LT(position_distance(*result.base_T_h1, c.base_T_h1), 1e-9);
}

}  // namespace
}  // namespace lapsurgie::kinematics
