#include "lapsurgie/teleop/demo_script.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

namespace lapsurgie::teleop {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Tip travel of the cycle (view frame, m) and the hand's wrist roll (rad).
constexpr double kRowOffset = 0.020;     ///< from the neutral tip to a peg row, along view y
constexpr double kPlunge = 0.015;        ///< along view z (depth)
/// A wrist bend that swings θ; slow enough that a stream arriving in bursts
/// (two lines in one 1 kHz cycle) stays under the 3 rad/s angular limit.
constexpr double kRoll = 50.0 * kPi / 180.0;
constexpr double kGripperRest = 0.3;     ///< rad of master gripper: jaw slightly open
constexpr double kGripperOpen = 0.8;
constexpr double kGripperClosed = 0.0;

/// The hand's state in the view frame relative to its start.
struct Hand {
  Eigen::Vector3d view_p = Eigen::Vector3d::Zero();  ///< m of master motion
  double roll = 0.0;                                 ///< rad about view x (a wrist bend)
  double gripper = kGripperRest;
};

/// One stretch of the cycle: from `begin` to `end` the hand moves by
/// `view_delta` (m of master), rolls to `roll` and sets the gripper to
/// `gripper`, with a minimum-jerk profile.
struct Move {
  double begin, end;
  Eigen::Vector3d view_delta;
  double roll_to;
  double gripper_to;
};

double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

class ScriptWriter {
 public:
  ScriptWriter(const TeleopConfig& config, const std::array<Eigen::Isometry3d, 2>& start)
      : view_R_master_(config.view_R_master), start_(start) {}

  void pedals(double t, const char* key, bool value) {
    char line[96];
    std::snprintf(line, sizeof line, R"({"t":%.3f,"%s":%s})", t, key, value ? "true" : "false");
    lines.emplace_back(line);
  }

  void engage(double t) {
    for (Arm arm : kArms) {
      char line[96];
      std::snprintf(line, sizeof line, R"({"t":%.3f,"arm":"%s","engage":true})", t,
                    std::string(to_string(arm)).c_str());
      lines.emplace_back(line);
    }
  }

  /// Both hands' samples at t; the left hand mirrors the right across view x.
  void sample(double t, const Hand& hand) {
    for (Arm arm : kArms) {
      Eigen::Vector3d view_p = hand.view_p;
      // Mirrored across the view's x: a bend about view x stays the same bend.
      const double roll = hand.roll;
      if (arm == Arm::left) view_p.x() = -view_p.x();
      const Eigen::Matrix3d view_R_roll = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Isometry3d& master_T_start = start_[index_of(arm)];
      const Eigen::Vector3d master_p = master_T_start.translation() + view_R_master_.transpose() * view_p;
      const Eigen::Quaterniond master_q(view_R_master_.transpose() * view_R_roll * view_R_master_ *
                                        master_T_start.linear());
      char line[256];
      std::snprintf(line, sizeof line,
                    R"({"t":%.3f,"arm":"%s","pose":{"p":[%.6f,%.6f,%.6f],"q":[%.9f,%.9f,%.9f,%.9f]},"gripper":%.4f})",
                    t, std::string(to_string(arm)).c_str(), master_p.x(), master_p.y(), master_p.z(),
                    master_q.x(), master_q.y(), master_q.z(), master_q.w(), hand.gripper);
      lines.emplace_back(line);
    }
  }

  std::vector<std::string> lines;

 private:
  Eigen::Matrix3d view_R_master_;
  std::array<Eigen::Isometry3d, 2> start_;
};

}  // namespace

std::array<Eigen::Isometry3d, 2> demo_hand_start(const TeleopConfig& config) {
  constexpr double kHalfShoulder = 0.1;  ///< m from the view's centre
  std::array<Eigen::Isometry3d, 2> start{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  start[index_of(Arm::left)].translation() = config.view_R_master.transpose() * Eigen::Vector3d(-kHalfShoulder, 0, 0);
  start[index_of(Arm::right)].translation() = config.view_R_master.transpose() * Eigen::Vector3d(kHalfShoulder, 0, 0);
  return start;
}

DemoScript make_demo_script(const TeleopConfig& config, double line_rate_hz) {
  // Master travel for a tip travel: the mapping divides by nothing, it multiplies by scale.
  const double per_tip = 1.0 / config.scale;
  const double row = kRowOffset * per_tip;
  const double plunge = kPlunge * per_tip;
  const Eigen::Vector3d along_y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d along_z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();

  // Engaged moves sum to zero and so do clutched ones: the cycle closes in
  // master space and in tip space.
  struct Stretch {
    Move move;
    bool clutched;
  };
  const std::vector<Stretch> stretches{
      {{1.0, 3.0, row * along_y, 0.0, kGripperRest}, false},            // over the first row
      {{3.0, 4.5, plunge * along_z, 0.0, kGripperOpen}, false},         // plunge, open
      {{4.5, 5.0, still, 0.0, kGripperClosed}, false},                  // grasp
      {{5.0, 6.5, -plunge * along_z, 0.0, kGripperClosed}, false},      // lift
      {{6.5, 9.0, -row * along_y, kRoll, kGripperClosed}, false},       // carry, rolling the wrist
      {{9.2, 11.0, row * along_y, kRoll, kGripperClosed}, true},        // clutched: re-centre the hand
      {{11.5, 14.0, -row * along_y, 0.0, kGripperClosed}, false},       // carry to the second row
      {{14.0, 15.5, plunge * along_z, 0.0, kGripperClosed}, false},     // lower
      {{15.5, 16.0, still, 0.0, kGripperOpen}, false},                  // release
      {{16.0, 17.5, -plunge * along_z, 0.0, kGripperRest}, false},      // lift
      {{17.7, 19.5, -row * along_y, 0.0, kGripperRest}, true},          // clutched: re-centre
      {{20.0, 22.5, row * along_y, 0.0, kGripperRest}, false},          // back to the middle
  };
  const double period = 23.0;

  ScriptWriter writer(config, demo_hand_start(config));

  Hand hand;
  writer.pedals(0.0, "operator_present", true);
  writer.pedals(0.0, "clutch", false);
  writer.sample(0.0, hand);
  writer.engage(0.5);
  const double step = 1.0 / line_rate_hz;
  for (const Stretch& stretch : stretches) {
    const Move& move = stretch.move;
    if (stretch.clutched) writer.pedals(move.begin - 0.1, "clutch", true);
    const Hand from = hand;
    const int steps = std::max(1, static_cast<int>(std::ceil((move.end - move.begin) / step)));
    for (int k = 1; k <= steps; ++k) {
      const double s = minimum_jerk(static_cast<double>(k) / steps);
      hand.view_p = from.view_p + s * move.view_delta;
      hand.roll = from.roll + s * (move.roll_to - from.roll);
      hand.gripper = from.gripper + s * (move.gripper_to - from.gripper);
      writer.sample(move.begin + (move.end - move.begin) * k / steps, hand);
    }
    if (stretch.clutched) writer.pedals(move.end + 0.2, "clutch", false);
  }
  writer.sample(period, hand);
  return DemoScript{std::move(writer.lines), period};
}

}  // namespace lapsurgie::teleop
