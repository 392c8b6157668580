// The G1's arm chains from the shipped URDF (docs/g1.md "Kinematics"):
// names and limits as in the file, forward kinematics against an independent
// NumPy implementation, the Jacobian against finite differences, refusals.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <thread>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"

namespace lapsurgie::robot {
namespace {

using teleop::Arm;

const G1ArmChain& left() { return G1Model::shipped().arm(Arm::left); }
const G1ArmChain& right() { return G1Model::shipped().arm(Arm::right); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string replaced_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string shipped_text() { return std::string(shipped_g1_urdf()); }

ArmVector random_q(const G1ArmChain& chain, std::mt19937_64& engine) {
  ArmVector q;
  for (int i = 0; i < 7; ++i) {
    const JointLimit& limit = chain.limits()[static_cast<std::size_t>(i)];
    q(i) = std::uniform_real_distribution<double>(limit.lower, limit.upper)(engine);
  }
  return q;
}

TEST(G1Model, ShippedUrdfNamesTheRobotAndItsJoints) {
  const G1Model& model = G1Model::shipped();
  EXPECT_EQ(model.robot_name(), "g1_29dof_rev_1_0");
  EXPECT_EQ(model.source(), "g1_29dof_rev_1_0.urdf");
  EXPECT_EQ(shipped_g1_urdf_name(), "g1_29dof_rev_1_0.urdf");
  for (const Arm side : teleop::kArms) {
    const G1ArmChain& chain = model.arm(side);
    const std::string s(teleop::to_string(side));
    EXPECT_EQ(chain.side(), side);
    const std::array<std::string, 7> expected{s + "_shoulder_pitch_joint", s + "_shoulder_roll_joint",
                                              s + "_shoulder_yaw_joint",   s + "_elbow_joint",
                                              s + "_wrist_roll_joint",     s + "_wrist_pitch_joint",
                                              s + "_wrist_yaw_joint"};
    EXPECT_EQ(chain.joint_names(), expected);
    const std::array<std::string, 3> waist{"waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint"};
    EXPECT_EQ(chain.waist_joint_names(), waist);
  }
}

TEST(G1Model, LimitsAreTheUrdfs) {
  // Values as written in resources/robots/unitree_g1/g1_29dof_rev_1_0.urdf.
  const std::array<JointLimit, 7> left_limits{{{-3.0892, 2.6704, 37.0},
                                               {-1.5882, 2.2515, 37.0},
                                               {-2.618, 2.618, 37.0},
                                               {-1.0472, 2.0944, 37.0},
                                               {-1.972222054, 1.972222054, 37.0},
                                               {-1.614429558, 1.614429558, 22.0},
                                               {-1.614429558, 1.614429558, 22.0}}};
  std::array<JointLimit, 7> right_limits = left_limits;
  right_limits[1] = {-2.2515, 1.5882, 37.0};  // shoulder roll mirrored
  const std::array<JointLimit, 3> waist{{{-2.618, 2.618, 32.0}, {-0.52, 0.52, 30.0}, {-0.52, 0.52, 30.0}}};
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(left().joint_names()[i]);
    EXPECT_DOUBLE_EQ(left().limits()[i].lower, left_limits[i].lower);
    EXPECT_DOUBLE_EQ(left().limits()[i].upper, left_limits[i].upper);
    EXPECT_DOUBLE_EQ(left().limits()[i].velocity, left_limits[i].velocity);
    EXPECT_DOUBLE_EQ(right().limits()[i].lower, right_limits[i].lower);
    EXPECT_DOUBLE_EQ(right().limits()[i].upper, right_limits[i].upper);
    EXPECT_DOUBLE_EQ(right().limits()[i].velocity, right_limits[i].velocity);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(left().waist_limits()[i].lower, waist[i].lower);
    EXPECT_DOUBLE_EQ(left().waist_limits()[i].upper, waist[i].upper);
    EXPECT_DOUBLE_EQ(left().waist_limits()[i].velocity, waist[i].velocity);
  }
}

struct FkCase {
  Arm arm;
  ArmVector q;
  WaistVector waist;
  Eigen::Vector3d p;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r;
};

// Made by bench/reference/g1_kinematics.py (xml.etree + NumPy, no code shared
// with core): G1Arm(SHIPPED_URDF, side).fk(q, waist), printed with %.15f.
std::vector<FkCase> reference_cases() {
  std::vector<FkCase> cases(6);
  auto set = [](FkCase& c, Arm arm, std::array<double, 7> q, std::array<double, 3> waist,
                std::array<double, 3> p, std::array<double, 9> r) {
    c.arm = arm;
    c.q = Eigen::Map<const ArmVector>(q.data());
    c.waist = Eigen::Map<const WaistVector>(waist.data());
    c.p = Eigen::Map<const Eigen::Vector3d>(p.data());
    c.r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.data());
  };
  set(cases[0], Arm::left, {0, 0, 0, 0, 0, 0, 0}, {0, 0, 0},
      {0.199774284843959, 0.148661704165979, 0.095232831745344},
      {0.999999980136940, 0.000191593295423, 0.000054937503465, -0.000191589998539, 0.999999979846004,
       -0.000060010526542, -0.000054948999972, 0.000059999999873, 0.999999996690304});
  set(cases[1], Arm::right, {0, 0, 0, 0, 0, 0, 0}, {0, 0, 0},
      {0.199774284843959, -0.148651704165979, 0.095232831745344},
      {0.999999980136940, -0.000191593295423, 0.000054937503465, 0.000191589998539, 0.999999979846004,
       0.000060010526542, -0.000054948999972, -0.000059999999873, 0.999999996690304});
  set(cases[2], Arm::left, {0.3, 0.4, -0.2, 1.1, 0.5, -0.6, 0.7}, {0, 0, 0},
      {-0.005007770695893, 0.251637196610556, -0.043427240805805},
      {0.842731624012808, 0.150681840966213, 0.516815627367989, 0.331105868116009, 0.611883632852869,
       -0.718308655068223, -0.424467094116704, 0.776462106383698, 0.465762045858519});
  set(cases[3], Arm::right, {-0.5, -0.3, 0.8, 0.2, -1.2, 0.9, -1.1}, {0, 0, 0},
      {0.251314870398792, -0.093227808938672, 0.130157070836000},
      {0.361588033535452, 0.925776495093105, 0.110417277348660, 0.115297455424372, -0.161922502500408,
       0.980044692836337, 0.925181382636200, -0.341641602146360, -0.165288913440191});
  set(cases[4], Arm::left, {-1.0, 0.2, 0.6, 0.9, -0.4, 0.3, -0.2}, {0.4, -0.1, 0.2},
      {0.263756170124012, 0.343121051071782, 0.107890118491378},
      {0.926358203825845, -0.368988987907521, -0.075548692957177, 0.302090937453114, 0.608097422635123,
       0.734137991179601, -0.224947868879110, -0.702897326348240, 0.674784265450257});
  set(cases[5], Arm::right, {0.7, -1.0, -0.6, 1.5, 1.0, -1.3, 0.5}, {-0.25, 0.15, -0.3},
      {-0.283452558588263, -0.395483192025976, 0.091261051596965},
      {0.329922015723096, 0.828223888356664, 0.452986373190825, -0.890678235981610, 0.114103086073205,
       0.440082680524080, 0.312799845731895, -0.548658068840638, 0.775326112036841});
  return cases;
}

TEST(G1Model, ForwardKinematicsMatchesTheIndependentReference) {
  int index = 0;
  for (const FkCase& c : reference_cases()) {
    SCOPED_TRACE("case " + std::to_string(index++));
    const Eigen::Isometry3d pelvis_T_wrist = G1Model::shipped().arm(c.arm).pelvis_T_wrist(c.waist, c.q);
    EXPECT_LT((pelvis_T_wrist.translation() - c.p).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((pelvis_T_wrist.linear() - Eigen::Matrix3d(c.r)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(G1Model, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  auto engine = test::seeded_engine("G1Model.Jacobian", 11);
  std::uniform_real_distribution<double> waist_angle(-0.5, 0.5);
  double worst = 0.0;
  for (const Arm side : teleop::kArms) {
    const G1ArmChain& chain = G1Model::shipped().arm(side);
    for (int trial = 0; trial < 100; ++trial) {
      const ArmVector q = random_q(chain, engine);
      const WaistVector waist(waist_angle(engine), waist_angle(engine), waist_angle(engine));
      ArmJacobian jacobian;
      const Eigen::Isometry3d pelvis_T_wrist = chain.pelvis_T_wrist(waist, q, jacobian);
      EXPECT_TRUE(pelvis_T_wrist.isApprox(chain.pelvis_T_wrist(waist, q), 1e-15));
      constexpr double h = 1e-6;
      for (int i = 0; i < 7; ++i) {
        ArmVector dq = ArmVector::Zero();
        dq(i) = h;
        const Eigen::Isometry3d plus = chain.pelvis_T_wrist(waist, q + dq);
        const Eigen::Isometry3d minus = chain.pelvis_T_wrist(waist, q - dq);
        const Eigen::Vector3d linear = (plus.translation() - minus.translation()) / (2 * h);
        const Eigen::AngleAxisd turn(plus.linear() * minus.linear().transpose());
        const Eigen::Vector3d angular = turn.angle() * turn.axis() / (2 * h);
        worst = std::max(worst, (linear - jacobian.col(i).head<3>()).cwiseAbs().maxCoeff());
        worst = std::max(worst, (angular - jacobian.col(i).tail<3>()).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(G1Model, CopiesAndThreadsEvaluateAlike) {
  // KDL caches joint poses inside its chain: each thread must evaluate its own.
  auto engine = test::seeded_engine("G1Model.Threads", 12);
  std::vector<ArmVector> qs;
  for (int i = 0; i < 2000; ++i) qs.push_back(random_q(left(), engine));
  std::vector<Eigen::Vector3d> expected;
  for (const ArmVector& q : qs)
    expected.push_back(left().pelvis_T_wrist(WaistVector::Zero(), q).translation());
  const G1ArmChain copy = left();
  std::array<double, 2> worst{0.0, 0.0};
  auto run = [&](const G1ArmChain& chain, std::size_t slot) {
    for (int repeat = 0; repeat < 5; ++repeat) {
      for (std::size_t i = 0; i < qs.size(); ++i) {
        const Eigen::Vector3d p = chain.pelvis_T_wrist(WaistVector::Zero(), qs[i]).translation();
        worst[slot] = std::max(worst[slot], (p - expected[i]).norm());
      }
    }
  };
  std::thread first(run, std::cref(left()), 0);
  std::thread second(run, std::cref(copy), 1);
  run(left(), 0);  // this thread too, on the same object as `first`
  first.join();
  second.join();
  EXPECT_EQ(worst[0], 0.0);
  EXPECT_EQ(worst[1], 0.0);
}

void expect_refused(const std::string& text, const std::vector<std::string>& words) {
  const auto parsed = G1Model::parse(text, "broken.urdf");
  ASSERT_FALSE(parsed);
  const std::string& message = parsed.error().message;
  EXPECT_EQ(message.rfind("broken.urdf: ", 0), 0u) << message;
  for (const std::string& word : words) EXPECT_NE(message.find(word), std::string::npos) << message;
}

TEST(G1Model, RefusesAMissingWristLink) {
  expect_refused(replaced_all(shipped_text(), "\"left_wrist_yaw_link\"", "\"left_wrist_yaw_link_2\""),
                 {"link 'left_wrist_yaw_link'", "missing", "left arm"});
}

TEST(G1Model, RefusesAPrismaticArmJoint) {
  expect_refused(replaced(shipped_text(), "<joint name=\"right_elbow_joint\" type=\"revolute\">",
                          "<joint name=\"right_elbow_joint\" type=\"prismatic\">"),
                 {"right_elbow_joint", "prismatic", "revolute"});
}

TEST(G1Model, RefusesAContinuousWaistJoint) {
  expect_refused(replaced(shipped_text(), "<joint name=\"waist_yaw_joint\" type=\"revolute\">",
                          "<joint name=\"waist_yaw_joint\" type=\"continuous\">"),
                 {"waist_yaw_joint", "continuous"});
}

TEST(G1Model, RefusesAJointWithoutLimits) {
  // urdfdom itself refuses a revolute joint without <limit>: its reason is kept.
  expect_refused(
      replaced(shipped_text(),
               "<limit effort=\"5\" velocity=\"22\" lower=\"-1.614429558\" upper=\"1.614429558\"/>", ""),
      {"left_wrist_pitch_joint", "limits"});
}

TEST(G1Model, RefusesBadLimits) {
  expect_refused(replaced(shipped_text(), "<limit lower=\"-1.0472\" upper=\"2.0944\"",
                          "<limit lower=\"2.0944\" upper=\"-1.0472\""),
                 {"left_elbow_joint", "lower < upper", "2.0944"});
  expect_refused(
      replaced(shipped_text(),
               "<limit effort=\"25\" velocity=\"37\" lower=\"-1.972222054\" upper=\"1.972222054\"/>",
               "<limit effort=\"25\" velocity=\"0\" lower=\"-1.972222054\" upper=\"1.972222054\"/>"),
      {"left_wrist_roll_joint", "velocity", "> 0"});
}

TEST(G1Model, RefusesAChainJoinedElsewhere) {
  expect_refused(replaced(shipped_text(),
                          "<parent link=\"torso_link\"/>\n    <child link=\"left_shoulder_pitch_link\"/>",
                          "<parent link=\"pelvis\"/>\n    <child link=\"left_shoulder_pitch_link\"/>"),
                 {"left_shoulder_pitch_joint", "'pelvis'", "'torso_link'"});
}

TEST(G1Model, RefusesTextThatIsNotUrdf) {
  expect_refused("<robot name=\"x\"><link name=\"a\"/>", {"not a usable URDF", "urdfdom"});
  expect_refused("", {"not a usable URDF"});
  expect_refused("<robot name=\"other\"><link name=\"pelvis\"/></robot>", {"waist_yaw_link", "missing"});
}

TEST(G1Model, LoadNamesAMissingFile) {
  const auto loaded = G1Model::load("/nonexistent/g1.urdf");
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().message.find("/nonexistent/g1.urdf"), std::string::npos) << loaded.error().message;
}

TEST(G1Model, AChainNotReadFromAUrdfRefusesToEvaluate) {
  const G1ArmChain empty;
  EXPECT_THROW((void)empty.pelvis_T_wrist(WaistVector::Zero(), ArmVector::Zero()), std::logic_error);
}

}  // namespace
}  // namespace lapsurgie::robot
