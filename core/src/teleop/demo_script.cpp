#include "lapsurgie/teleop/demo_script.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace lapsurgie::teleop {
namespace {

constexpr double kMasterReach = kDemoMasterReach;
/// Master speed while clutched (m/s peak): the tips hold, only the hands move.
constexpr double kClutchedSpeed = 0.35;
constexpr double kClutchPress = 0.1;    ///< s from the pedal to the hands moving
constexpr double kClutchRelease = 0.2;  ///< s from the hands stopping to the pedal's release
constexpr double kAfterClutch = 0.2;    ///< s from the release to the next move

double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

/// One hand of the master: where it is in the view frame relative to its start.
struct Hand {
  Eigen::Vector3d view_p = Eigen::Vector3d::Zero();  ///< m of master motion
  double gripper = kDemoGripperClosed;
};
using Hands = std::array<Hand, 2>;

bool within_reach(const Eigen::Vector3d& view_p) { return view_p.cwiseAbs().maxCoeff() <= kMasterReach + 1e-12; }

class ScriptWriter {
 public:
  ScriptWriter(const TeleopConfig& config, const std::array<Eigen::Isometry3d, 2>& start, double line_rate_hz)
      : view_R_master_(config.view_R_master), start_(start), step_(1.0 / line_rate_hz) {}

  void pedal(double t, const char* key, bool value) {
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

  /// Both hands' samples at t; the hands keep the orientation they started with.
  void sample(double t, const Hands& hands) {
    for (Arm arm : kArms) {
      const Hand& hand = hands[index_of(arm)];
      const Eigen::Isometry3d& master_T_start = start_[index_of(arm)];
      const Eigen::Vector3d master_p = master_T_start.translation() + view_R_master_.transpose() * hand.view_p;
      const Eigen::Quaterniond master_q(master_T_start.linear());
      char line[256];
      std::snprintf(line, sizeof line,
                    R"({"t":%.3f,"arm":"%s","pose":{"p":[%.6f,%.6f,%.6f],"q":[%.9f,%.9f,%.9f,%.9f]},"gripper":%.4f})",
                    t, std::string(to_string(arm)).c_str(), master_p.x(), master_p.y(), master_p.z(),
                    master_q.x(), master_q.y(), master_q.z(), master_q.w(), hand.gripper);
      lines.emplace_back(line);
    }
  }

  /// Minimum-jerk motion of both hands from `from` to `to` over [begin, end].
  void glide(double begin, double end, const Hands& from, const Hands& to) {
    const int steps = std::max(1, static_cast<int>(std::ceil((end - begin) / step_)));
    Hands now = from;
    for (int k = 1; k <= steps; ++k) {
      const double s = minimum_jerk(static_cast<double>(k) / steps);
      for (int i = 0; i < 2; ++i) {
        now[i].view_p = from[i].view_p + s * (to[i].view_p - from[i].view_p);
        now[i].gripper = from[i].gripper + s * (to[i].gripper - from[i].gripper);
      }
      sample(begin + (end - begin) * k / steps, now);
    }
  }

  std::vector<std::string> lines;

 private:
  Eigen::Matrix3d view_R_master_;
  std::array<Eigen::Isometry3d, 2> start_;
  double step_;
};

/// Plays the phases on the hands, clutching (both arms: the pedal is shared)
/// whenever a stroke would leave the master's reach.
class Player {
 public:
  Player(const TeleopConfig& config, double line_rate_hz)
      : writer_(config, demo_hand_start(config), line_rate_hz),
        view_R_base_(Eigen::Quaterniond(config.base_T_cam.linear()).normalized().toRotationMatrix().transpose()),
        per_tip_(1.0 / config.scale) {}

  void start(double engage_at, double first_move) {
    writer_.pedal(0.0, "operator_present", true);
    writer_.pedal(0.0, "clutch", false);
    writer_.sample(0.0, hands_);
    writer_.engage(engage_at);
    t_ = first_move;
  }

  void play(const DemoPhase& phase, const std::array<Eigen::Vector3d, 2>& tip_from) {
    // The mapping moves the tip by scale · base_R_cam · (view motion of the hand).
    std::array<Eigen::Vector3d, 2> stroke;
    double longest = 0.0;
    for (int i = 0; i < 2; ++i) {
      stroke[i] = per_tip_ * view_R_base_ * (phase.tip[i] - tip_from[i]);
      longest = std::max(longest, stroke[i].cwiseAbs().maxCoeff());
    }
    const int pieces = std::max(1, static_cast<int>(std::ceil(longest / (1.9 * kMasterReach))));
    const Hands begin = hands_;
    for (int piece = 1; piece <= pieces; ++piece) {
      Hands to = hands_;
      bool fits = true;
      for (int i = 0; i < 2; ++i) {
        to[i].view_p += stroke[i] / pieces;
        to[i].gripper = begin[i].gripper + (phase.gripper[i] - begin[i].gripper) * piece / pieces;
        fits = fits && within_reach(to[i].view_p);
      }
      if (!fits) {
        recentre(stroke, pieces);
        for (int i = 0; i < 2; ++i) to[i].view_p = hands_[i].view_p + stroke[i] / pieces;
      }
      const double duration = phase.duration / pieces;
      writer_.glide(t_, t_ + duration, hands_, to);
      hands_ = to;
      t_ += duration;
    }
  }

  /// Clutches the hands back to their starts (the tips hold) and stops at `period`.
  double finish() {
    if (hands_[0].view_p.norm() > 0.0 || hands_[1].view_p.norm() > 0.0) {
      Hands to = hands_;
      for (Hand& hand : to) hand.view_p.setZero();
      clutched_glide(to);
    }
    t_ = std::ceil((t_ + 0.5) * 1000.0) / 1000.0;  // on the lines' millisecond grid
    writer_.sample(t_, hands_);
    return t_;
  }

  std::vector<std::string> take_lines() { return std::move(writer_.lines); }
  [[nodiscard]] double now() const { return t_; }

 private:
  /// Clutched, each hand goes where the next stroke is centred on its start.
  void recentre(const std::array<Eigen::Vector3d, 2>& stroke, int pieces) {
    Hands to = hands_;
    for (int i = 0; i < 2; ++i) to[i].view_p = -0.5 * stroke[i] / pieces;
    clutched_glide(to);
  }

  void clutched_glide(const Hands& to) {
    double distance = 0.0;
    for (int i = 0; i < 2; ++i) distance = std::max(distance, (to[i].view_p - hands_[i].view_p).norm());
    const double duration = std::max(0.6, 1.875 * distance / kClutchedSpeed);
    writer_.pedal(t_, "clutch", true);
    writer_.glide(t_ + kClutchPress, t_ + kClutchPress + duration, hands_, to);
    hands_ = to;
    t_ += kClutchPress + duration + kClutchRelease;
    writer_.pedal(t_, "clutch", false);
    t_ += kAfterClutch;
  }

  ScriptWriter writer_;
  Eigen::Matrix3d view_R_base_;
  double per_tip_;
  Hands hands_{};
  double t_ = 0.0;
};

}  // namespace

std::array<Eigen::Isometry3d, 2> demo_hand_start(const TeleopConfig& config) {
  constexpr double kHalfShoulder = 0.1;  ///< m from the view's centre
  std::array<Eigen::Isometry3d, 2> start{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  start[index_of(Arm::left)].translation() = config.view_R_master.transpose() * Eigen::Vector3d(-kHalfShoulder, 0, 0);
  start[index_of(Arm::right)].translation() = config.view_R_master.transpose() * Eigen::Vector3d(kHalfShoulder, 0, 0);
  return start;
}

DemoScript make_demo_script(const TeleopConfig& config, const PegTransferLayout& layout, double line_rate_hz) {
  const std::array<Eigen::Vector3d, 2> neutral{config.arm(Arm::left).base_T_tt_neutral.translation(),
                                               config.arm(Arm::right).base_T_tt_neutral.translation()};
  const std::vector<DemoPhase> phases = peg_transfer_phases(layout, neutral);
  Player player(config, line_rate_hz);
  player.start(0.5, kDemoLeadIn);
  std::array<Eigen::Vector3d, 2> tips = neutral;
  for (const DemoPhase& phase : phases) {
    player.play(phase, tips);
    tips = phase.tip;
  }
  const double period = player.finish();
  return DemoScript{player.take_lines(), period};
}

DemoScript make_demo_script(const TeleopConfig& config, double line_rate_hz) {
  return make_demo_script(config, default_peg_transfer_layout(), line_rate_hz);
}

}  // namespace lapsurgie::teleop
