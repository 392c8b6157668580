// Capturing registration poses (sessions.hpp): the target seen sharp with
// a pose, the tool turned or moved since every kept capture, and the
// robot's motion matching what the camera saw.
#include <algorithm>
#include <cmath>

#include "calibration/pose_statistics.hpp"
#include "calibration/session_checks.hpp"
#include "lapsurgie/calibration/sessions.hpp"

namespace lapsurgie::calibration {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// How much the rotation the robot reports between two captures differs
// from the one the camera saw. Both are one motion seen in two frames
// (A = X B X⁻¹), so their angles agree whatever base_T_cam is.
double motion_mismatch(const HandEyeSample& a, const HandEyeSample& b) {
  const double robot = detail::angle_between(a.base_T_gripper.linear(), b.base_T_gripper.linear());
  const double camera =
      detail::angle_between(a.target.cam_T_board.linear(), b.target.cam_T_board.linear());
  return std::abs(robot - camera);
}

}  // namespace

RegistrationSession::RegistrationSession(CharucoBoardSpec target, CameraIntrinsics intrinsics,
                                         RegistrationCaptureRules rules)
    : target_(std::move(target)), intrinsics_(intrinsics), rules_(rules) {}

FrameCheck RegistrationSession::add_frame(const GrayImageView& image,
                                          const Eigen::Isometry3d& base_T_gripper, std::string name) {
  Detection detection = detect_charuco(image, target_, &intrinsics_);
  if (!base_T_gripper.matrix().allFinite()) {
    return detail::refuse({FrameVerdict::no_pose, "the robot's tool pose is not finite"},
                          std::move(detection), refused_, last_reason_);
  }
  if (auto refusal = detail::check_count(static_cast<int>(detection.corners.size()), rules_.min_corners,
                                         "target corners", "turn the target towards the endoscope")) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  if (auto refusal = detail::check_sharpness(detection.sharpness, rules_.min_sharpness)) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  auto pose = charuco_pose(detection, target_, intrinsics_);
  if (!pose) {
    return detail::refuse({FrameVerdict::no_pose, "no target pose: " + pose.error().message},
                          std::move(detection), refused_, last_reason_);
  }
  const HandEyeSample sample{base_T_gripper, pose.value()};
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    const double turned =
        detail::angle_between(kept_[i].base_T_gripper.linear(), base_T_gripper.linear());
    const double moved =
        (kept_[i].base_T_gripper.translation() - base_T_gripper.translation()).norm();
    if (turned < rules_.min_pose_change && moved < rules_.min_position_change) {
      return detail::refuse(
          {FrameVerdict::duplicate_view,
           "pose too close to capture " + std::to_string(i + 1) + ": turn the tool " +
               detail::number(rules_.min_pose_change * kDeg, 0) + "° or move it " +
               detail::number(rules_.min_position_change * 1000.0, 0) + " mm"},
          std::move(detection), refused_, last_reason_);
    }
  }
  if (!kept_.empty()) {
    std::vector<double> mismatch;
    for (const auto& kept : kept_) mismatch.push_back(motion_mismatch(kept, sample));
    const double typical = detail::median(mismatch);
    if (typical > rules_.max_motion_mismatch) {
      return detail::refuse(
          {FrameVerdict::inconsistent,
           "robot and camera disagree: the tool turned " + detail::number(typical * kDeg, 1) +
               "° differently than the target seen (limit " +
               detail::number(rules_.max_motion_mismatch * kDeg, 1) +
               "°): hold the tool still while capturing"},
          std::move(detection), refused_, last_reason_);
    }
  }
  kept_.push_back(sample);
  names_.push_back(std::move(name));
  FrameCheck check;
  check.verdict = FrameVerdict::kept;
  check.pose = pose.value();
  check.detection = std::move(detection);
  return check;
}

SessionProgress RegistrationSession::progress() const {
  std::vector<Eigen::Isometry3d> grippers;
  for (const auto& sample : kept_) grippers.push_back(sample.base_T_gripper);
  SessionProgress progress;
  progress.frames_kept = static_cast<int>(kept_.size());
  progress.frames_refused = refused_;
  progress.frames_needed = rules_.solve.min_poses;
  const double needed = rules_.solve.min_rotation_range;
  progress.coverage = needed <= 0.0 ? 1.0 : std::min(1.0, detail::rotation_range(grippers) / needed);
  progress.last_reason = last_reason_;
  return progress;
}

Expected<RegistrationResult> RegistrationSession::solve(UnixMillis now) const {
  auto solved = solve_registration(kept_, intrinsics_, rules_.solve);
  if (!solved) return solved.error();
  RegistrationResult result = std::move(solved).value();
  result.board = target_.source;
  result.inputs = names_;
  result.time = now;
  return result;
}

void RegistrationSession::clear() {
  kept_.clear();
  names_.clear();
  refused_ = 0;
  last_reason_.clear();
}

}  // namespace lapsurgie::calibration
