// The G1 arm IK (docs/g1.md "Kinematics"): FK∘IK round trips, limits and
// speed never exceeded, statuses as defined, continuity along trajectories.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/robot/g1_arm_ik.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;

constexpr double kCycle = 0.002;  // s: 500 Hz
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRoundTripPosition = 1e-4;               // m
constexpr double kRoundTripRotation = 0.05 * M_PI / 180;  // rad
// rad: the G1's elbow is 90° bent at 0 and straight near 1.45 (inside its
// range, up to 2.09: hyperextension), where the arm is singular.
constexpr double kStretchedElbow = 1.45;

G1ArmIk make_ik(Arm side, IkOptions options = {}) { return G1ArmIk(G1Model::shipped().arm(side), options); }

ArmVector random_inside(const G1ArmIk& ik, std::mt19937_64& engine) {
  ArmVector q;
  for (int i = 0; i < 7; ++i)
    q(i) = std::uniform_real_distribution<double>(ik.lower()(i), ik.upper()(i))(engine);
  return q;
}

// Away from the stretched elbow (tested on its own below).
ArmVector random_well_conditioned(const G1ArmIk& ik, std::mt19937_64& engine) {
  ArmVector q = random_inside(ik, engine);
  while (std::abs(q(3) - kStretchedElbow) < 0.1) q = random_inside(ik, engine);
  return q;
}

Eigen::Isometry3d fk(const G1ArmIk& ik, const ArmVector& q) {
  return ik.chain().pelvis_T_wrist(WaistVector::Zero(), q);
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Everything an answer must satisfy whatever the target.
void expect_safe(const G1ArmIk& ik, const IkResult& result, const ArmVector& q_last, double dt) {
  ASSERT_TRUE(result.q.allFinite());
  EXPECT_TRUE((result.q.array() >= ik.lower().array()).all()) << result.q.transpose();
  EXPECT_TRUE((result.q.array() <= ik.upper().array()).all()) << result.q.transpose();
  if (std::isfinite(dt)) {
    const ArmVector step = (result.q - q_last).cwiseAbs();
    EXPECT_TRUE((step.array() <= ik.speed_limit().array() * dt * (1 + 1e-12)).all()) << step.transpose();
  }
  EXPECT_FALSE(std::isnan(result.position_error));
  EXPECT_FALSE(std::isnan(result.rotation_error));
  EXPECT_GE(result.position_error, 0.0);
  EXPECT_GE(result.rotation_error, 0.0);
}

bool at_a_bound(const G1ArmIk& ik, const ArmVector& q) {
  return ((q - ik.lower()).array() <= 1e-9).any() || ((ik.upper() - q).array() <= 1e-9).any();
}

// With no speed limit the answer is the solver's own solution: the status
// can be checked against its definition.
void expect_status_as_defined(const G1ArmIk& ik, const IkResult& result) {
  const bool reached = result.position_error <= ik.options().position_tolerance &&
                       result.rotation_error <= ik.options().rotation_tolerance;
  switch (result.status) {
    case IkStatus::ok: EXPECT_TRUE(reached); break;
    case IkStatus::limited:
      EXPECT_FALSE(reached);
      EXPECT_TRUE(at_a_bound(ik, result.q));
      break;
    case IkStatus::unreachable:
      EXPECT_FALSE(reached);
      EXPECT_FALSE(at_a_bound(ik, result.q));
      break;
  }
}

TEST(G1ArmIk, LimitsAndSpeedsComeFromTheUrdfAndTheOptions) {
  IkOptions options;
  options.limit_margin = 0.1;
  options.velocity_fraction = 0.5;
  options.max_joint_speed = 15.0;
  const G1ArmIk ik = make_ik(Arm::left, options);
  for (int i = 0; i < 7; ++i) {
    const JointLimit& limit = ik.chain().limits()[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(ik.lower()(i), limit.lower + 0.1);
    EXPECT_DOUBLE_EQ(ik.upper()(i), limit.upper - 0.1);
    EXPECT_DOUBLE_EQ(ik.speed_limit()(i), std::min(limit.velocity * 0.5, 15.0));  // 15 or 11 rad/s
  }
  EXPECT_DOUBLE_EQ(make_ik(Arm::right).speed_limit()(6), 6.0);  // the default cap
}

TEST(G1ArmIk, RefusesBadOptions) {
  IkOptions options;
  options.limit_margin = -0.1;
  ASSERT_TRUE(find_ik_option_violation(options));
  EXPECT_NE(find_ik_option_violation(options)->find("limit_margin"), std::string::npos);
  EXPECT_THROW(make_ik(Arm::left, options), std::invalid_argument);
  options = IkOptions{};
  options.limit_margin = 1.7;  // the wrist pitch spans 3.23 rad: nothing left
  EXPECT_THROW(make_ik(Arm::left, options), std::invalid_argument);
  for (auto bad : {&IkOptions::velocity_fraction, &IkOptions::max_joint_speed, &IkOptions::position_tolerance,
                   &IkOptions::rotation_tolerance, &IkOptions::position_weight, &IkOptions::posture_gain}) {
    options = IkOptions{};
    options.*bad = kNan;
    EXPECT_TRUE(find_ik_option_violation(options));
  }
  options = IkOptions{};
  options.max_iterations = 0;
  EXPECT_TRUE(find_ik_option_violation(options));
  options = IkOptions{};
  options.posture(2) = kInf;
  EXPECT_TRUE(find_ik_option_violation(options));
  EXPECT_FALSE(find_ik_option_violation(IkOptions{}));
  EXPECT_THROW(G1ArmIk(G1ArmChain{}, IkOptions{}), std::invalid_argument);
}

TEST(G1ArmIk, RoundTripsWarmStartedFromANearbyQ) {
  auto engine = test::seeded_engine("G1ArmIk.RoundTripWarm", 21);
  std::normal_distribution<double> nudge(0.0, 0.03);
  int count = 0;
  for (const Arm side : teleop::kArms) {
    const G1ArmIk ik = make_ik(side);
    for (int trial = 0; trial < 5000; ++trial, ++count) {
      const ArmVector q_true = random_well_conditioned(ik, engine);
      const Eigen::Isometry3d target = fk(ik, q_true);
      ArmVector q_last = q_true;
      for (int i = 0; i < 7; ++i) q_last(i) += nudge(engine);
      q_last = q_last.cwiseMax(ik.lower()).cwiseMin(ik.upper());
      const IkResult result = ik.solve(target, WaistVector::Zero(), q_last, kInf);
      ASSERT_EQ(result.status, IkStatus::ok) << "trial " << trial << " q " << q_true.transpose();
      const Eigen::Isometry3d reached = fk(ik, result.q);
      EXPECT_LE((reached.translation() - target.translation()).norm(), kRoundTripPosition);
      EXPECT_LE(angle_between(reached.linear(), target.linear()), kRoundTripRotation);
      EXPECT_NEAR(result.position_error, (reached.translation() - target.translation()).norm(), 1e-12);
      expect_safe(ik, result, q_last, kInf);
    }
  }
  EXPECT_EQ(count, 10000);
}

TEST(G1ArmIk, RoundTripsFromAFarSeedOverSeveralCycles) {
  auto engine = test::seeded_engine("G1ArmIk.RoundTripFar", 22);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  int ok = 0;
  int total = 0;
  for (const Arm side : teleop::kArms) {
    const G1ArmIk ik = make_ik(side);
    for (int trial = 0; trial < 1000; ++trial, ++total) {
      const ArmVector q_true = random_well_conditioned(ik, engine);
      const Eigen::Isometry3d target = fk(ik, q_true);
      ArmVector q = q_true;  // up to 0.5 rad off in every joint
      for (int i = 0; i < 7; ++i) q(i) += offset(engine);
      q = q.cwiseMax(ik.lower()).cwiseMin(ik.upper());
      IkResult result;
      for (int cycle = 0; cycle < 10; ++cycle) {
        result = ik.solve(target, WaistVector::Zero(), q, kInf);
        expect_safe(ik, result, q, kInf);
        q = result.q;
        if (result.status == IkStatus::ok) break;
      }
      if (result.status != IkStatus::ok) continue;
      ++ok;
      const Eigen::Isometry3d reached = fk(ik, result.q);
      EXPECT_LE((reached.translation() - target.translation()).norm(), kRoundTripPosition);
      EXPECT_LE(angle_between(reached.linear(), target.linear()), kRoundTripRotation);
    }
  }
  // A local method may end against a limit away from the target's own
  // configuration (a local minimum of the bounded problem); it must be rare.
  EXPECT_GE(ok, total * 99 / 100) << ok << " of " << total;
}

TEST(G1ArmIk, NearTheStretchedElbowAnswersStayWithinTheRoundTripTolerance) {
  // Targets on the edge of the workspace: the solver converges slowly there
  // and may stop just short of its own tolerance, reporting so.
  auto engine = test::seeded_engine("G1ArmIk.Stretched", 26);
  std::normal_distribution<double> nudge(0.0, 0.03);
  std::uniform_real_distribution<double> elbow(kStretchedElbow - 0.1, kStretchedElbow + 0.1);
  int ok = 0;
  for (const Arm side : teleop::kArms) {
    const G1ArmIk ik = make_ik(side);
    for (int trial = 0; trial < 1000; ++trial) {
      ArmVector q_true = random_inside(ik, engine);
      q_true(3) = elbow(engine);
      const Eigen::Isometry3d target = fk(ik, q_true);
      ArmVector q_last = q_true;
      for (int i = 0; i < 7; ++i) q_last(i) += nudge(engine);
      q_last = q_last.cwiseMax(ik.lower()).cwiseMin(ik.upper());
      const IkResult result = ik.solve(target, WaistVector::Zero(), q_last, kInf);
      expect_safe(ik, result, q_last, kInf);
      expect_status_as_defined(ik, result);
      ok += result.status == IkStatus::ok ? 1 : 0;
      const Eigen::Isometry3d reached = fk(ik, result.q);
      EXPECT_LE((reached.translation() - target.translation()).norm(), kRoundTripPosition) << trial;
      EXPECT_LE(angle_between(reached.linear(), target.linear()), kRoundTripRotation) << trial;
    }
  }
  EXPECT_GE(ok, 1980);
}

TEST(G1ArmIk, AWarmStartTakesFewerIterationsThanACold) {
  auto engine = test::seeded_engine("G1ArmIk.WarmVsCold", 23);
  long warm = 0;
  long cold = 0;
  const G1ArmIk ik = make_ik(Arm::right);
  for (int trial = 0; trial < 500; ++trial) {
    const ArmVector q_true = random_inside(ik, engine);
    const Eigen::Isometry3d target = fk(ik, q_true);
    const ArmVector near = (q_true + ArmVector::Constant(0.01)).cwiseMin(ik.upper());
    warm += ik.solve(target, WaistVector::Zero(), near, kInf).iterations;
    cold += ik.solve(target, WaistVector::Zero(), ArmVector::Zero(), kInf).iterations;
  }
  EXPECT_LT(warm * 2, cold) << "warm " << warm << " cold " << cold;
}

TEST(G1ArmIk, StaysSafeOnRandomAndAdversarialTargets) {
  auto engine = test::seeded_engine("G1ArmIk.Adversarial", 24);
  std::uniform_real_distribution<double> box(-1.2, 1.2);
  std::array<int, 3> statuses{0, 0, 0};  // ok, limited, unreachable
  for (const Arm side : teleop::kArms) {
    const G1ArmIk ik = make_ik(side);
    std::vector<Eigen::Isometry3d> targets;
    for (int i = 0; i < 600; ++i) {  // anywhere, mostly out of reach or behind the back
      Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
      target.linear() = test::random_rotation(engine);
      target.translation() = Eigen::Vector3d(box(engine), box(engine), box(engine));
      targets.push_back(target);
    }
    for (const double far : {0.6, 2.0, 1e3, 1e300}) {  // beyond reach, straight out and behind
      for (const Eigen::Vector3d& direction :
           {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
            Eigen::Vector3d(0, side == Arm::left ? 1 : -1, 0), Eigen::Vector3d(0, 0, -1)}) {
        Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
        target.translation() = far * direction;
        targets.push_back(target);
      }
    }
    ArmVector singular = ArmVector::Zero();
    singular(1) = side == Arm::left ? M_PI / 2 : -M_PI / 2;  // shoulder pitch and yaw axes aligned
    targets.push_back(fk(ik, singular));
    ArmVector stretched = ArmVector::Zero();  // the arm straight down (elbow at its stretch singularity)
    stretched(3) = kStretchedElbow;
    const Eigen::Isometry3d reach = fk(ik, stretched);
    for (const double beyond : {0.0, 0.01, 0.05, 0.3}) {  // along the forearm: out of reach
      Eigen::Isometry3d target = reach;
      target.translation() += beyond * reach.linear().col(0);
      targets.push_back(target);
    }
    for (const Eigen::Isometry3d& target : targets) {
      for (int start = 0; start < 2; ++start) {
        const ArmVector q_last = start == 0 ? random_inside(ik, engine)
                                            : ArmVector(singular.cwiseMin(ik.upper()).cwiseMax(ik.lower()));
        const IkResult cycle = ik.solve(target, WaistVector::Zero(), q_last, kCycle);
        expect_safe(ik, cycle, q_last, kCycle);
        const IkResult free = ik.solve(target, WaistVector::Zero(), q_last, kInf);
        expect_safe(ik, free, q_last, kInf);
        expect_status_as_defined(ik, free);
        ++statuses[static_cast<std::size_t>(free.status)];
      }
    }
  }
  // Each status occurs: the checks above saw all three.
  EXPECT_GT(statuses[0], 0);
  EXPECT_GT(statuses[1], 0);
  EXPECT_GT(statuses[2], 0);
}

TEST(G1ArmIk, NonFiniteOrNonRigidInputsAnswerTheLastQ) {
  const G1ArmIk ik = make_ik(Arm::left);
  const ArmVector q_last = (ik.lower() + ik.upper()) / 2;
  const Eigen::Isometry3d good = fk(ik, ArmVector::Zero());
  std::vector<Eigen::Isometry3d> bad(5, good);
  bad[0].translation().x() = kNan;
  bad[1].translation().y() = kInf;
  bad[2].linear()(1, 2) = kNan;
  bad[3].linear() *= 2.0;                          // not orthonormal
  bad[4].linear() = -Eigen::Matrix3d::Identity();  // a reflection
  for (const Eigen::Isometry3d& target : bad) {
    const IkResult result = ik.solve(target, WaistVector::Zero(), q_last, kCycle);
    EXPECT_EQ(result.status, IkStatus::unreachable);
    EXPECT_EQ(result.q, q_last);
    expect_safe(ik, result, q_last, kCycle);
  }
  for (const double dt : {0.0, -1.0, kNan}) {
    EXPECT_EQ(ik.solve(good, WaistVector::Zero(), q_last, dt).status, IkStatus::unreachable);
    EXPECT_EQ(ik.solve(good, WaistVector::Zero(), q_last, dt).q, q_last);
  }
  EXPECT_EQ(ik.solve(good, WaistVector(kNan, 0, 0), q_last, kCycle).q, q_last);
  // A non-finite or out-of-limit q_last: the answer is still inside the URDF
  // limits; a joint that starts inside the margin (here: beyond the URDF
  // limit, clamped to it) is never moved further out, and never jumped in.
  ArmVector broken = q_last;
  broken(0) = kNan;
  broken(3) = 1e9;
  const IkResult result = ik.solve(good, WaistVector::Zero(), broken, kCycle);
  ASSERT_TRUE(result.q.allFinite());
  const JointLimit& elbow = ik.chain().limits()[3];
  EXPECT_LE(result.q(3), elbow.upper);
  EXPECT_GE(result.q(3), elbow.upper - ik.speed_limit()(3) * kCycle - 1e-12);
  for (int i : {1, 2, 4, 5, 6}) {
    EXPECT_TRUE(result.q(i) >= ik.lower()(i) && result.q(i) <= ik.upper()(i)) << "joint " << i;
  }
}

// A smooth joint trajectory inside the limits, the elbow bent (q3 in
// [-0.1, 0.9], well short of the stretched elbow).
struct Trajectory {
  ArmVector centre, amplitude, phase;
  double omega;
  ArmVector at(double t) const {
    return centre + amplitude.cwiseProduct((omega * t + phase.array()).sin().matrix());
  }
};

Trajectory random_trajectory(const G1ArmIk& ik, std::mt19937_64& engine) {
  Trajectory trajectory;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const ArmVector span = ik.upper() - ik.lower();
  for (int i = 0; i < 7; ++i) {
    trajectory.amplitude(i) = 0.15 * span(i) * unit(engine);
    trajectory.centre(i) = ik.lower()(i) + trajectory.amplitude(i) +
                           (span(i) - 2 * trajectory.amplitude(i)) * (0.25 + 0.5 * unit(engine));
    trajectory.phase(i) = 2 * M_PI * unit(engine);
  }
  trajectory.centre(3) = 0.4;
  trajectory.amplitude(3) = 0.5;
  trajectory.omega = 2 * M_PI * (0.2 + 0.5 * unit(engine));  // 0.2–0.7 Hz
  return trajectory;
}

TEST(G1ArmIk, FollowsSmoothTrajectoriesWithoutJumpsOrBranchFlips) {
  auto engine = test::seeded_engine("G1ArmIk.Trajectories", 25);
  for (const Arm side : teleop::kArms) {
    const G1ArmIk ik = make_ik(side);
    for (int trajectory_index = 0; trajectory_index < 10; ++trajectory_index) {
      SCOPED_TRACE("trajectory " + std::to_string(trajectory_index));
      const Trajectory trajectory = random_trajectory(ik, engine);
      ArmVector q = trajectory.at(0.0);
      double worst_step = 0.0;
      double worst_reference_step = 0.0;
      double worst_position = 0.0;
      int not_ok = 0;
      for (int k = 1; k <= 2500; ++k) {
        const double t = k * kCycle;
        const Eigen::Isometry3d target = fk(ik, trajectory.at(t));
        const IkResult result = ik.solve(target, WaistVector::Zero(), q, kCycle);
        expect_safe(ik, result, q, kCycle);
        if (result.status != IkStatus::ok) ++not_ok;
        worst_step = std::max(worst_step, (result.q - q).cwiseAbs().maxCoeff());
        worst_reference_step = std::max(worst_reference_step,
                                        (trajectory.at(t) - trajectory.at(t - kCycle)).cwiseAbs().maxCoeff());
        worst_position = std::max(worst_position, result.position_error);
        EXPECT_LT(result.q(3), kStretchedElbow - 0.2) << "the elbow flipped at cycle " << k;
        q = result.q;
      }
      EXPECT_EQ(not_ok, 0);
      EXPECT_LE(worst_position, kRoundTripPosition);
      // No branch flip: the answer moves about as much as the reference does.
      EXPECT_LE(worst_step, 3 * worst_reference_step + 2e-3) << "reference " << worst_reference_step;
    }
  }
}

TEST(G1ArmIk, AFarTargetIsApproachedAtTheSpeedLimit) {
  const G1ArmIk ik = make_ik(Arm::left);
  ArmVector goal = ArmVector::Zero();
  goal(3) = 1.5;
  goal(0) = -1.0;
  const Eigen::Isometry3d target = fk(ik, goal);
  ArmVector q = ArmVector::Zero();
  int cycles = 0;
  IkResult result;
  do {
    result = ik.solve(target, WaistVector::Zero(), q, kCycle);
    expect_safe(ik, result, q, kCycle);
    if (cycles == 0) EXPECT_TRUE(result.speed_limited);
    q = result.q;
  } while (result.speed_limited && ++cycles < 1000);
  EXPECT_GT(cycles, 50);  // 1.5 rad at 6 rad/s takes 125 cycles
  EXPECT_EQ(result.status, IkStatus::ok);
  EXPECT_LE(result.position_error, ik.options().position_tolerance);
}

}  // namespace
}  // namespace lapsurgie::robot
