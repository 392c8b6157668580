// Grasper and tip speed limiter (teleop.md): the jaw map and its rate limits,
// and the speed limiter's clamping along the requested step. Expected values
// come from teleop.md directly, with random streams from a printed seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/grasper.hpp"
#include "lapsurgie/teleop/speed_limiter.hpp"
#include "teleop_pose_fixtures.hpp"

namespace lapsurgie::teleop {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using math::deg_to_rad;
using test::random_pose;
using test::random_unit;
using test::rotation;
using test::same_pose;

// ---------------------------------------------------------------- grasper

TEST(TeleopGrasper, JawIsTheClampedLinearMapOfTheGripper) {
  const double jaw_max = kinematics::shipped_profile().jaw_max;
  ASSERT_NEAR(jaw_max, deg_to_rad(60.0), 1e-12);
  const GrasperConfig config;
  const Grasper grasper(config, jaw_max);
  EXPECT_DOUBLE_EQ(grasper.jaw_for(config.g_zero), 0.0);
  EXPECT_DOUBLE_EQ(grasper.jaw_for(config.g_zero - 0.3), 0.0);
  EXPECT_DOUBLE_EQ(grasper.jaw_for(config.g_max), jaw_max);
  EXPECT_DOUBLE_EQ(grasper.jaw_for(config.g_max + 0.5), jaw_max);
  EXPECT_NEAR(grasper.jaw_for(0.5 * (config.g_zero + config.g_max)), 0.5 * jaw_max, 1e-15);
  EXPECT_NEAR(grasper.jaw_for(config.g_zero + 0.25 * (config.g_max - config.g_zero)),
              0.25 * jaw_max, 1e-15);
  GrasperConfig degenerate;
  degenerate.g_max = degenerate.g_zero;
  EXPECT_THROW(Grasper(degenerate, jaw_max), std::invalid_argument);
}

TEST(TeleopGrasper, RateLimitedTo720AndTo36ForTheFirstSecondAfterRestart) {
  const GrasperConfig config;
  ASSERT_NEAR(config.jaw_rate, deg_to_rad(720.0), 1e-12);
  ASSERT_NEAR(config.jaw_rate_slow, deg_to_rad(36.0), 1e-12);
  const double dt = 0.002;
  Grasper grasper(config, deg_to_rad(60.0));
  const double t0 = 10.0;
  grasper.reset(0.0, t0);
  grasper.restart_slow(t0);
  // Full open request: 36°/s for a second, then 720°/s until 60°.
  for (int i = 1; i <= 250; ++i) grasper.update(config.g_max, t0 + i * dt);  // 0.5 s
  EXPECT_NEAR(grasper.jaw(), deg_to_rad(18.0), 1e-9);
  EXPECT_TRUE(grasper.slow_at(t0 + 0.5));
  for (int i = 251; i <= 500; ++i) grasper.update(config.g_max, t0 + i * dt);  // 1 s
  EXPECT_NEAR(grasper.jaw(), deg_to_rad(36.0), 1e-9);
  for (int i = 501; i <= 510; ++i) grasper.update(config.g_max, t0 + i * dt);  // + 20 ms fast
  EXPECT_NEAR(grasper.jaw(), deg_to_rad(36.0 + 720.0 * 0.02), 1e-9);
  EXPECT_FALSE(grasper.slow_at(t0 + 1.02));
  for (int i = 511; i <= 530; ++i) grasper.update(config.g_max, t0 + i * dt);
  EXPECT_DOUBLE_EQ(grasper.jaw(), deg_to_rad(60.0));
  // Closing after the slow window: 720°/s.
  grasper.update(config.g_zero, t0 + 531 * dt);
  EXPECT_NEAR(grasper.jaw(), deg_to_rad(60.0 - 720.0 * 0.002), 1e-9);
  // A clutch release restarts the slow window.
  grasper.restart_slow(t0 + 531 * dt);
  grasper.update(config.g_zero, t0 + 532 * dt);
  EXPECT_NEAR(grasper.jaw(), deg_to_rad(60.0 - 720.0 * 0.002 - 36.0 * 0.002), 1e-9);
}

TEST(TeleopGrasper, RandomStreamsNeverExceedTheRatesAndStayInRange) {
  auto engine = test::seeded_engine("TeleopGrasper.RandomStreams", 36720);
  const GrasperConfig config;
  const double jaw_max = deg_to_rad(60.0);
  std::uniform_real_distribution<double> gripper(-0.5, 1.6);
  std::uniform_real_distribution<double> dt_dist(0.0005, 0.004);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Grasper grasper(config, jaw_max);
  double t = 0.0;
  grasper.reset(0.0, t);
  double restart = -1e9;
  for (int i = 0; i < 20000; ++i) {
    if (unit(engine) < 0.001) grasper.restart_slow(restart = t);
    const double previous = grasper.jaw();
    const double t_next = t + dt_dist(engine);
    const double g =
        unit(engine) < 0.1 ? gripper(engine) : (unit(engine) < 0.5 ? config.g_zero : config.g_max);
    const double jaw = grasper.update(g, t_next);
    ASSERT_TRUE(std::isfinite(jaw));
    EXPECT_GE(jaw, 0.0);
    EXPECT_LE(jaw, jaw_max);
    const bool slow =
        t_next <= restart + config.slow_period;  // the whole step inside the slow window
    const bool fast = t >= restart + config.slow_period;
    const double rate = std::abs(jaw - previous) / (t_next - t);
    // A step straddling the end of the slow window is bounded by the fast rate.
    EXPECT_LE(rate, (slow ? config.jaw_rate_slow : config.jaw_rate) * (1 + 1e-9));
    // Reached: a request beyond the allowed step moves by exactly the allowed step.
    const double wanted = grasper.jaw_for(g);
    if (fast && std::abs(wanted - previous) > config.jaw_rate * (t_next - t)) {
      EXPECT_NEAR(rate, config.jaw_rate, 1e-6);
    }
    t = t_next;
  }
}

TEST(TeleopGrasper, NonFiniteInputsHold) {
  Grasper grasper(GrasperConfig{}, deg_to_rad(60.0));
  grasper.reset(0.3, 0.0);
  EXPECT_DOUBLE_EQ(grasper.update(std::nan(""), 0.01), 0.3);
  EXPECT_DOUBLE_EQ(grasper.update(INFINITY, 0.02), 0.3);
  EXPECT_DOUBLE_EQ(grasper.update(0.0, std::nan("")), 0.3);
  EXPECT_DOUBLE_EQ(grasper.update(0.0, 0.02), 0.3);  // time did not advance
  EXPECT_LT(grasper.update(0.0, 0.03), 0.3);
  EXPECT_TRUE(std::isfinite(grasper.jaw()));
}

// ---------------------------------------------------------------- speed limiter

TEST(TeleopSpeed, RandomStreamsNeverExceedTheLimitsAndClampAlongTheRequestedStep) {
  auto engine = test::seeded_engine("TeleopSpeed.RandomStreams", 1503);
  const LimitsConfig limits;
  ASSERT_DOUBLE_EQ(limits.tip_speed, 0.15);
  ASSERT_DOUBLE_EQ(limits.tip_angular_speed, 3.0);
  std::uniform_real_distribution<double> log_distance(std::log(1e-7), std::log(0.05));
  std::uniform_real_distribution<double> log_angle(std::log(1e-7), std::log(2.5));
  std::uniform_real_distribution<double> dt_dist(0.0008, 0.003);
  SpeedLimiter limiter(limits);
  double t = 0.0;
  limiter.reset(random_pose(engine, 0.3), t);
  int clamped = 0;
  int passed = 0;
  for (int i = 0; i < 20000; ++i) {
    const Isometry3d from = limiter.last();
    const double dt = dt_dist(engine);
    // A requested step of random size: position along a random direction, rotation about a random
    // axis.
    const Vector3d direction = random_unit(engine);
    const Vector3d axis = random_unit(engine);
    Isometry3d request = from;
    request.translation() += std::exp(log_distance(engine)) * direction;
    request.linear() = rotation(axis, std::exp(log_angle(engine))) * from.linear();
    const double requested_distance = (request.translation() - from.translation()).norm();
    const double requested_angle = math::rotation_distance(from.linear(), request.linear());

    const Isometry3d out = limiter.limit(request, t += dt);
    const Vector3d step = out.translation() - from.translation();
    const Vector3d rotation_step = math::so3_log(out.linear() * from.linear().transpose());
    EXPECT_LE(step.norm(), limits.tip_speed * dt * (1 + 1e-9));
    EXPECT_LE(rotation_step.norm(), limits.tip_angular_speed * dt * (1 + 1e-9));

    const bool within = requested_distance <= limits.tip_speed * dt &&
                        requested_angle <= limits.tip_angular_speed * dt;
    if (within) {
      ++passed;
      EXPECT_EQ(limiter.status(), SpeedLimitStatus::passed);
      EXPECT_TRUE(out.matrix() == request.matrix());
    } else {
      ++clamped;
      EXPECT_TRUE(limiter.clamped());
      // Same direction and axis, one common fraction, and one of the limits reached.
      EXPECT_GT(step.dot(direction), 0.0);
      EXPECT_LT(step.cross(direction).norm(), 1e-9 * std::max(step.norm(), 1e-12) + 1e-15);
      // Matrix rounding (~1e-16) limits how well a tiny rotation's axis and angle are known.
      const double angle_noise = 1e-14;
      EXPECT_LT((rotation_step.normalized() - axis).norm(),
                1e-9 + angle_noise / rotation_step.norm());
      const double fraction = step.norm() / requested_distance;
      EXPECT_NEAR(rotation_step.norm(), fraction * requested_angle,
                  1e-9 * requested_angle + angle_noise);
      const double reached = std::max(step.norm() / (limits.tip_speed * dt),
                                      rotation_step.norm() / (limits.tip_angular_speed * dt));
      EXPECT_NEAR(reached, 1.0, 1e-6);
    }
  }
  EXPECT_GT(clamped, 1000);
  EXPECT_GT(passed, 1000);
}

TEST(TeleopSpeed, AFarTargetIsApproachedAtTheLimitNeverStepped) {
  const LimitsConfig limits;
  SpeedLimiter limiter(limits);
  const double dt = 0.002;
  limiter.reset(Isometry3d::Identity(), 0.0);
  Isometry3d goal = Isometry3d::Identity();
  goal.translation() = Vector3d(0.03, 0.0, 0.0);  // 30 mm: 0.2 s at 0.15 m/s
  double previous_x = 0.0;
  int cycles = 0;
  for (; cycles < 1000; ++cycles) {
    const Isometry3d out = limiter.limit(goal, (cycles + 1) * dt);
    EXPECT_LE(out.translation().x() - previous_x, limits.tip_speed * dt * (1 + 1e-9));
    previous_x = out.translation().x();
    if (limiter.status() == SpeedLimitStatus::passed) break;
    EXPECT_TRUE(limiter.clamped());
  }
  EXPECT_NEAR(cycles, 100, 1);
  EXPECT_TRUE(same_pose(limiter.last(), goal, 0.0));
}

TEST(TeleopSpeed, ResetRestartsFromTheGivenPoseAndBadInputHolds) {
  SpeedLimiter limiter(0.15, 3.0);
  EXPECT_THROW(SpeedLimiter(0.0, 3.0), std::invalid_argument);
  Isometry3d start = Isometry3d::Identity();
  start.translation() = Vector3d(1.0, 2.0, 3.0);
  limiter.reset(start, 1.0);
  Isometry3d goal = start;
  goal.translation().x() += 1.0;
  const Isometry3d out = limiter.limit(goal, 1.01);
  EXPECT_NEAR(out.translation().x(), 1.0 + 0.15 * 0.01, 1e-12);
  Isometry3d bad = goal;
  bad.translation().y() = std::nan("");
  EXPECT_TRUE(same_pose(limiter.limit(bad, 1.02), out, 0.0));
  EXPECT_EQ(limiter.status(), SpeedLimitStatus::held);
  EXPECT_TRUE(same_pose(limiter.limit(goal, 1.02), out, 0.0));  // time did not advance
  EXPECT_EQ(limiter.status(), SpeedLimitStatus::held);
  // The held cycle was published: the next step is bounded over one cycle only.
  EXPECT_NEAR(limiter.limit(goal, 1.03).translation().x(), out.translation().x() + 0.15 * 0.01,
              1e-12);
  limiter.reset(goal, 2.0);
  EXPECT_TRUE(same_pose(limiter.limit(goal, 2.002), goal, 0.0));
  EXPECT_EQ(limiter.status(), SpeedLimitStatus::passed);
}

}  // namespace
}  // namespace lapsurgie::teleop
