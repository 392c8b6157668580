// ArmFollower: the first-order lag (63 % after τ), the speed limits on large
// steps, the hold on command timeout (one event per episode) and the resume.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/sim/arm_follower.hpp"
#include "teleop_pose_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using teleop::Arm;
using teleop::Event;

Isometry3d start_pose() {
  Isometry3d pose = Isometry3d::Identity();
  pose.translation() = Vector3d(0.31, 0.15, 0.125);
  pose.linear() = test::rotation(Vector3d(1.0, 2.0, 3.0).normalized(), 0.7);
  return pose;
}

Isometry3d moved(const Isometry3d& pose, const Vector3d& base_step, const Vector3d& axis,
                 double angle) {
  Isometry3d out = pose;
  out.translation() += base_step;
  out.linear() = test::rotation(axis.normalized(), angle) * pose.linear();
  return out;
}

double distance(const Isometry3d& a, const Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double angle(const Isometry3d& a, const Isometry3d& b) {
  return math::rotation_distance(a.linear(), b.linear());
}

// Steps the follower to `t` (proposal accepted), resending `target` first when given.
void advance(ArmFollower& follower, double t, std::vector<Event>& events,
             const Isometry3d* target = nullptr) {
  if (target) follower.set_target(*target, t, events);
  follower.settle(follower.propose(t, events), t);
}

TEST(SimArmFollower, LagReaches63PercentOfASmallStepAfterTau) {
  const FollowerLimits limits;  // τ 30 ms
  ArmFollower follower(Arm::left, start_pose(), limits, 0.0);
  std::vector<Event> events;
  const Isometry3d target = moved(start_pose(), Vector3d(0.001, -0.0005, 0.0002),
                                  Vector3d(0.0, 0.0, 1.0), 0.01);
  const double dt = 0.001;
  follower.set_target(target, 0.0, events);
  for (int k = 1; k <= 30; ++k) advance(follower, k * dt, events, &target);
  const double expected = 1.0 - std::exp(-1.0);  // 63.2 %
  EXPECT_NEAR(distance(follower.pose(), start_pose()) / distance(target, start_pose()), expected,
              1e-9);
  EXPECT_NEAR(angle(follower.pose(), start_pose()) / angle(target, start_pose()), expected, 1e-9);
  // Straight toward the target, not elsewhere.
  const Vector3d moved_by = follower.pose().translation() - start_pose().translation();
  const Vector3d wanted = target.translation() - start_pose().translation();
  EXPECT_NEAR(moved_by.normalized().dot(wanted.normalized()), 1.0, 1e-12);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, follower_events::following);
}

TEST(SimArmFollower, LagDoesNotDependOnTheStepSize) {
  // Two 1 ms steps close as much as one 2 ms step: the exact exponential.
  const FollowerLimits limits;
  const Isometry3d target = moved(start_pose(), Vector3d(0.002, 0.0, 0.0), Vector3d::UnitX(), 0.0);
  std::vector<Event> events;
  ArmFollower fine(Arm::left, start_pose(), limits, 0.0);
  ArmFollower coarse(Arm::left, start_pose(), limits, 0.0);
  fine.set_target(target, 0.0, events);
  coarse.set_target(target, 0.0, events);
  for (int k = 1; k <= 20; ++k) advance(fine, k * 0.001, events);
  for (int k = 1; k <= 10; ++k) advance(coarse, k * 0.002, events);
  EXPECT_LT(distance(fine.pose(), coarse.pose()), 1e-15);
}

TEST(SimArmFollower, SpeedLimitsAreNeverExceededOnALargeStep) {
  auto engine = test::seeded_engine("SimArmFollower.SpeedLimitsAreNeverExceededOnALargeStep", 4711);
  std::uniform_real_distribution<double> jitter(0.0005, 0.004);
  FollowerLimits limits;
  limits.max_linear_speed = 0.25;
  limits.max_angular_speed = 4.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Isometry3d target = moved(start_pose(), test::random_vector(engine, 0.3),
                                    test::random_unit(engine), 3.0);
    ArmFollower follower(Arm::right, start_pose(), limits, 0.0);
    std::vector<Event> events;
    double t = 0.0;
    bool linear_bound = false, angular_bound = false;
    while (t < 3.0) {
      const double dt = jitter(engine);
      t += dt;
      const Isometry3d before = follower.pose();
      advance(follower, t, events, &target);
      const double d = distance(before, follower.pose());
      const double a = angle(before, follower.pose());
      ASSERT_LE(d, limits.max_linear_speed * dt * (1.0 + 1e-12)) << "trial " << trial;
      ASSERT_LE(a, limits.max_angular_speed * dt * (1.0 + 1e-9) + 1e-15) << "trial " << trial;
      linear_bound = linear_bound || d > 0.99 * limits.max_linear_speed * dt;
      angular_bound = angular_bound || a > 0.99 * limits.max_angular_speed * dt;
    }
    EXPECT_TRUE(linear_bound && angular_bound) << "the large step must hit both limits";
    EXPECT_TRUE(test::same_pose(follower.pose(), target, 1e-6)) << "and still arrive";
  }
}

TEST(SimArmFollower, HoldsAfterTheCommandTimeoutAndSaysSoOnce) {
  const FollowerLimits limits;  // 50 ms
  ArmFollower follower(Arm::left, start_pose(), limits, 0.0);
  std::vector<Event> events;
  const Isometry3d target = moved(start_pose(), Vector3d(0.05, 0.0, 0.0), Vector3d::UnitZ(), 0.0);
  follower.set_target(target, 0.0, events);
  events.clear();
  double t = 0.0;
  for (int k = 1; k <= 24; ++k) advance(follower, t = k * 0.002, events);
  advance(follower, t = 0.0499, events);  // just inside the 50 ms: still following
  EXPECT_TRUE(events.empty());
  EXPECT_FALSE(follower.holding());
  advance(follower, t = 0.052, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, follower_events::command_timeout);
  EXPECT_EQ(events[0].message, "left arm holding, no servo_cp for 50 ms");
  EXPECT_EQ(events[0].arm, Arm::left);
  EXPECT_DOUBLE_EQ(events[0].t, 0.052);
  EXPECT_TRUE(follower.holding());
  EXPECT_EQ(follower.hold_episodes(), 1u);
  // It stopped where it was, short of the target, and stays there.
  const Isometry3d held = follower.pose();
  EXPECT_GT(distance(held, target), 0.01);
  EXPECT_TRUE(follower.target().isApprox(held, 0.0));
  for (int k = 27; k <= 500; ++k) advance(follower, k * 0.002, events);
  EXPECT_EQ(events.size(), 1u) << "one event per hold episode";
  EXPECT_TRUE(follower.pose().isApprox(held, 0.0));
  EXPECT_EQ(follower.hold_episodes(), 1u);
}

TEST(SimArmFollower, ResumesOnTheNextCommandAndSaysSo) {
  ArmFollower follower(Arm::right, start_pose(), FollowerLimits{}, 0.0);
  std::vector<Event> events;
  const Isometry3d target = moved(start_pose(), Vector3d(0.0, 0.02, 0.0), Vector3d::UnitZ(), 0.0);
  follower.set_target(target, 0.0, events);
  for (int k = 1; k <= 100; ++k) advance(follower, k * 0.002, events);
  ASSERT_TRUE(follower.holding());
  const Isometry3d held = follower.pose();
  events.clear();
  advance(follower, 0.202, events, &target);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, follower_events::command_resumed);
  EXPECT_EQ(events[0].message, "right arm following servo_cp again after 202 ms without");
  EXPECT_FALSE(follower.holding());
  EXPECT_GT(distance(follower.pose(), held), 0.0);
  for (int k = 102; k <= 400; ++k) advance(follower, k * 0.002, events, &target);
  EXPECT_TRUE(test::same_pose(follower.pose(), target, 1e-9));
  EXPECT_EQ(events.size(), 1u);
  // A second silence is a second episode.
  for (int k = 401; k <= 450; ++k) advance(follower, k * 0.002, events);
  EXPECT_EQ(follower.hold_episodes(), 2u);
}

TEST(SimArmFollower, NoTimeoutBeforeTheFirstCommand) {
  ArmFollower follower(Arm::left, start_pose(), FollowerLimits{}, 0.0);
  std::vector<Event> events;
  for (int k = 1; k <= 200; ++k) advance(follower, k * 0.002, events);
  EXPECT_TRUE(events.empty());
  EXPECT_TRUE(follower.holding());
  EXPECT_EQ(follower.hold_episodes(), 0u);
  EXPECT_TRUE(follower.pose().isApprox(start_pose(), 0.0));
  EXPECT_FALSE(follower.last_command().has_value());
}

TEST(SimArmFollower, ZeroTauFollowsAtTheSpeedLimitOnly) {
  FollowerLimits limits;
  limits.tau = 0.0;
  ArmFollower follower(Arm::left, start_pose(), limits, 0.0);
  std::vector<Event> events;
  const Isometry3d near = moved(start_pose(), Vector3d(0.0001, 0.0, 0.0), Vector3d::UnitZ(), 0.001);
  advance(follower, 0.002, events, &near);
  EXPECT_TRUE(follower.pose().isApprox(near, 1e-12));
}

TEST(SimArmFollower, RefusesLimitsOutOfRange) {
  FollowerLimits bad;
  bad.tau = -0.01;
  EXPECT_EQ(find_follower_violation(bad), "tau: must be a finite number >= 0 s (got -0.01)");
  bad = FollowerLimits{};
  bad.max_linear_speed = 0.0;
  EXPECT_TRUE(find_follower_violation(bad).has_value());
  bad = FollowerLimits{};
  bad.command_timeout = std::nan("");
  EXPECT_THROW(ArmFollower(Arm::left, start_pose(), bad, 0.0), std::invalid_argument);
  EXPECT_FALSE(find_follower_violation(FollowerLimits{}).has_value());
}

}  // namespace
}  // namespace lapsurgie::sim
