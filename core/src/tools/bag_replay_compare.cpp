#include "bag_replay_compare.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

namespace lapsurgie::tools {
namespace {

double position_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return (Eigen::Vector3d(a[0], a[1], a[2]) - Eigen::Vector3d(b[0], b[1], b[2])).norm();
}

/// One cycle of one arm: the first field that differs, if any.
struct ArmComparison {
  const teleop::TelemetryRecord& recorded;
  const teleop::ArmTelemetry& rec;
  const teleop::ArmTelemetry& rep;
  teleop::Arm arm;
  std::optional<BagReplayDivergence> first;

  void differ(std::string field, nlohmann::json recorded_value, nlohmann::json replayed_value,
              std::optional<double> difference) {
    if (first) return;
    first = BagReplayDivergence{recorded.t, recorded.cycle, arm, std::move(field), std::move(recorded_value),
                                std::move(replayed_value), difference};
  }
};

}  // namespace

double quaternion_distance(const std::array<double, 4>& a_xyzw, const std::array<double, 4>& b_xyzw) {
  const Eigen::Quaterniond a(a_xyzw[3], a_xyzw[0], a_xyzw[1], a_xyzw[2]);
  const Eigen::Quaterniond b(b_xyzw[3], b_xyzw[0], b_xyzw[1], b_xyzw[2]);
  const Eigen::Quaterniond a_q_b = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(a_q_b.vec().norm(), std::abs(a_q_b.w()));
}

void Comparison::compare(const teleop::TelemetryRecord& recorded, const teleop::TelemetryRecord& replayed,
                         BagReplayReport& report) const {
  ++report.compared;
  bool divergent = false;
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    ArmComparison c{recorded, recorded.arms[i], replayed.arms[i], arm, std::nullopt};
    const bool state_differs = c.rec.state != c.rep.state || c.rec.published != c.rep.published;
    if (c.rec.state != c.rep.state) {
      c.differ("state", std::string(teleop::to_string(c.rec.state)), std::string(teleop::to_string(c.rep.state)),
               std::nullopt);
    }
    if (c.rec.published != c.rep.published) c.differ("published", c.rec.published, c.rep.published, std::nullopt);
    if (state_differs) ++report.state_mismatches;
    if (c.rec.published && c.rep.published) {
      const double wrist_p = position_distance(c.rec.command_ee_position, c.rep.command_ee_position);
      const double wrist_r = quaternion_distance(c.rec.command_ee_quaternion_xyzw, c.rep.command_ee_quaternion_xyzw);
      const double tip_p = position_distance(c.rec.command_tt_position, c.rep.command_tt_position);
      const double tip_r = quaternion_distance(c.rec.command_tt_quaternion_xyzw, c.rep.command_tt_quaternion_xyzw);
      const double jaw = std::abs(c.rec.jaw - c.rep.jaw);
      report.max_position = std::max({report.max_position, wrist_p, tip_p});
      report.max_rotation = std::max({report.max_rotation, wrist_r, tip_r});
      report.max_jaw = std::max(report.max_jaw, jaw);
      if (!(wrist_p <= tolerances_.position)) {
        c.differ("wrist_position", c.rec.command_ee_position, c.rep.command_ee_position, wrist_p);
      }
      if (!(wrist_r <= tolerances_.rotation)) {
        c.differ("wrist_rotation", c.rec.command_ee_quaternion_xyzw, c.rep.command_ee_quaternion_xyzw, wrist_r);
      }
      if (!(tip_p <= tolerances_.position)) {
        c.differ("tip_position", c.rec.command_tt_position, c.rep.command_tt_position, tip_p);
      }
      if (!(tip_r <= tolerances_.rotation)) {
        c.differ("tip_rotation", c.rec.command_tt_quaternion_xyzw, c.rep.command_tt_quaternion_xyzw, tip_r);
      }
      if (!(jaw <= tolerances_.jaw)) c.differ("jaw", c.rec.jaw, c.rep.jaw, jaw);
    }
    if (c.first) {
      divergent = true;
      if (!report.first_divergence) report.first_divergence = std::move(c.first);
    }
  }
  if (divergent) ++report.divergent_cycles;
}

nlohmann::json to_json(const BagReplayReport& report) {
  nlohmann::json first = nullptr;
  if (const auto& d = report.first_divergence) {
    first = {{"t", d->t},
             {"cycle", d->cycle},
             {"arm", std::string(teleop::to_string(d->arm))},
             {"field", d->field},
             {"recorded", d->recorded},
             {"replayed", d->replayed},
             {"difference", d->difference ? nlohmann::json(*d->difference) : nlohmann::json(nullptr)}};
  }
  return {{"cycles", report.cycles},
          {"compared", report.compared},
          {"divergent_cycles", report.divergent_cycles},
          {"first_divergence", first},
          {"max_difference",
           {{"position_m", report.max_position}, {"rotation_rad", report.max_rotation}, {"jaw_rad", report.max_jaw}}},
          {"state_mismatches", report.state_mismatches},
          {"servo_cp",
           {{"checked", report.servo_checked},
            {"matched", report.servo_matched},
            {"without_command", report.servo_without_command}}},
          {"warnings", report.warnings}};
}

}  // namespace lapsurgie::tools

namespace lapsurgie::tools {

void ServoCheck::add(const teleop::TelemetryRecord& replayed) {
  for (teleop::Arm arm : teleop::kArms) {
    const teleop::ArmTelemetry& out = replayed.arms[teleop::index_of(arm)];
    if (!out.published || out.master_stamp_ns == 0) continue;
    auto& commands = commands_[teleop::index_of(arm)];
    const Command command{out.master_stamp_ns, out.command_ee_position, out.command_ee_quaternion_xyzw};
    // A hold re-publishes the same command: kept once.
    if (!commands.empty() && commands.back().stamp_ns == command.stamp_ns &&
        commands.back().position == command.position && commands.back().quaternion_xyzw == command.quaternion_xyzw) {
      continue;
    }
    commands.push_back(command);
  }
}

void ServoCheck::check(const std::vector<RecordedServo>& servo, BagReplayReport& report,
                       std::vector<std::string>& warnings) const {
  std::array<std::vector<Command>, 2> sorted = commands_;
  for (auto& commands : sorted) {
    std::stable_sort(commands.begin(), commands.end(),
                     [](const Command& a, const Command& b) { return a.stamp_ns < b.stamp_ns; });
  }
  std::size_t unmatched = 0;
  std::optional<std::string> first_unmatched;
  for (const RecordedServo& message : servo) {
    if (message.stamp_ns == 0) continue;
    ++report.servo_checked;
    const auto& commands = sorted[teleop::index_of(message.arm)];
    auto it = std::lower_bound(commands.begin(), commands.end(), message.stamp_ns,
                               [](const Command& c, std::int64_t stamp) { return c.stamp_ns < stamp; });
    if (it == commands.end() || it->stamp_ns != message.stamp_ns) {
      ++report.servo_without_command;
      continue;
    }
    bool matched = false;
    for (; it != commands.end() && it->stamp_ns == message.stamp_ns && !matched; ++it) {
      matched = position_distance(it->position, message.position) <= tolerances_.position &&
                quaternion_distance(it->quaternion_xyzw, message.quaternion_xyzw) <= tolerances_.rotation;
    }
    if (matched) {
      ++report.servo_matched;
    } else {
      ++unmatched;
      if (!first_unmatched) {
        first_unmatched = std::string(teleop::to_string(message.arm)) + " servo_cp of stamp " +
                          std::to_string(message.stamp_ns);
      }
    }
  }
  // A diverged replay differs from the sent commands as it does from the
  // telemetry (the counts say so); an agreeing one means the bag disagrees with itself.
  if (unmatched > 0 && !report.diverged()) {
    warnings.push_back(std::to_string(unmatched) + " servo_cp message(s) differ from the replayed command of " +
                       "their stamp (the first: " + *first_unmatched + "): the bag's commands and its telemetry disagree");
  }
}

}  // namespace lapsurgie::tools
