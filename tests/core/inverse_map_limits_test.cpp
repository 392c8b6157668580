#include <gtest/gtest.h>

#include <cmath>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {
namespace {

using math::deg_to_rad;

// Configurations with one angle beyond θmax, up to 60°, and the other inside.
// (With both beyond, the other Euler branch (ψ+π, ±90°−θ1, θ2∓90°) is an
// exact in-limit solution for k = 2: see BothAnglesBeyondCanStillBeExact.)
test::Configuration random_beyond_limit(const InstrumentProfile& profile, std::mt19937_64& engine) {
  std::uniform_real_distribution<double> beyond(profile.theta_max + deg_to_rad(0.5), deg_to_rad(60));
  std::uniform_real_distribution<double> any(-profile.theta_max, profile.theta_max);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  double theta1 = any(engine);
  double theta2 = any(engine);
  const double forced = (coin(engine) ? 1.0 : -1.0) * beyond(engine);
  (coin(engine) ? theta1 : theta2) = forced;
  const double l0_min = profile.l12 / std::cos(theta1) + 0.02;
  const double l0 = l0_min + unit(engine) * (profile.l1 - 0.02 - l0_min);
  return test::configuration_from_angles(profile, test::random_rotation(engine),
                                         Eigen::Vector3d(0.02, -0.01, 0.05), theta1, theta2, l0);
}

TEST(InverseMapLimits, LimitedTargetsStayNearTheLimitAndBeatTheClippedClosedForm) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  auto engine = test::seeded_engine("LimitedTargets", 60);
  for (int i = 0; i < 1000; ++i) {
    const test::Configuration c = random_beyond_limit(profile, engine);
    const Eigen::Isometry3d tip = test::tip_of(profile, c);
    const InverseResult result = map.solve(tip, c.base_p_rcm);
    ASSERT_EQ(result.status, Status::limited) << "sample " << i << ": " << result.error;
    ASSERT_TRUE(result.has_pose());
    EXPECT_TRUE(result.limit_active);
    EXPECT_GT(result.iterations, 0);
    EXPECT_LE(std::abs(result.theta1), profile.theta_max + deg_to_rad(0.5)) << "sample " << i;
    EXPECT_LE(std::abs(result.theta2), profile.theta_max + deg_to_rad(0.5)) << "sample " << i;
    const double solved = test::paper_cost(profile, *result.base_T_h1, c.base_p_rcm, tip);
    const test::Configuration clipped = test::clipped(profile, c);
    const double clipped_cost = test::paper_cost(profile, clipped.base_T_h1, c.base_p_rcm, tip);
    EXPECT_LE(solved, clipped_cost + 1e-15) << "sample " << i;
    // Reported residuals are those of the returned pose.
    const ForwardResult check = forward_map(profile, *result.base_T_h1, c.base_p_rcm);
    EXPECT_NEAR(result.position_residual, (check.base_T_tt.translation() - tip.translation()).norm(), 1e-15);
    EXPECT_NEAR(result.theta1, check.theta1, 1e-15);
  }
}

TEST(InverseMapLimits, BothAnglesBeyondCanStillBeExact) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(50), deg_to_rad(55), 0.25);
  const Eigen::Isometry3d tip = test::tip_of(profile, c);
  const InverseResult result = map.solve(tip, c.base_p_rcm);
  ASSERT_EQ(result.status, Status::ok) << result.error;
  EXPECT_NEAR(result.theta1, deg_to_rad(40), 1e-9);
  EXPECT_NEAR(result.theta2, deg_to_rad(55 - 90), 1e-9);
  EXPECT_LT(result.position_residual, 1e-9);
  EXPECT_LT(result.orientation_residual, 1e-9);
}

TEST(InverseMapLimits, LastSolutionAsSeedGivesTheSameAnswer) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(55), deg_to_rad(10), 0.25);
  const Eigen::Isometry3d tip = test::tip_of(profile, c);
  const InverseResult cold = map.solve(tip, c.base_p_rcm);
  ASSERT_EQ(cold.status, Status::limited);
  const InverseResult warm = map.solve(tip, c.base_p_rcm, cold.base_T_h1);
  ASSERT_EQ(warm.status, Status::limited);
  EXPECT_NEAR(warm.theta1, cold.theta1, 1e-5);
  EXPECT_NEAR(warm.theta2, cold.theta2, 1e-5);
  EXPECT_LE(test::paper_cost(profile, *warm.base_T_h1, c.base_p_rcm, tip),
            test::paper_cost(profile, *cold.base_T_h1, c.base_p_rcm, tip) * (1 + 1e-9));
}

TEST(InverseMapLimits, AnInvalidSeedIsIgnoredNotTrusted) {
  const InstrumentProfile& profile = shipped_profile();
  const InverseMap map(profile);
  const test::Configuration c = test::configuration_from_angles(
      profile, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), deg_to_rad(50), 0.0, 0.25);
  const Eigen::Isometry3d tip = test::tip_of(profile, c);
  const Eigen::Isometry3d on_axis(Eigen::Translation3d(0, 0, 0.3));  // no valid chain
  const InverseResult result = map.solve(tip, c.base_p_rcm, on_axis);
  EXPECT_EQ(result.status, Status::limited);
  EXPECT_LE(std::abs(result.theta1), profile.theta_max + deg_to_rad(0.5));
}

}  // namespace
}  // namespace lapsurgie::kinematics
