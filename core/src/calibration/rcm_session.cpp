// Capturing frames of the static trainer board (sessions.hpp): enough
// markers, sharp, a pose, and that pose where the others are.
#include <cmath>

#include "calibration/pose_statistics.hpp"
#include "calibration/session_checks.hpp"
#include "lapsurgie/calibration/sessions.hpp"

namespace lapsurgie::calibration {

namespace {
constexpr double kDeg = 180.0 / 3.14159265358979323846;
}  // namespace

RcmSession::RcmSession(TrainerBoardSpec board, CameraIntrinsics intrinsics,
                       Eigen::Isometry3d base_T_camera, RcmCaptureRules rules)
    : board_(std::move(board)),
      intrinsics_(intrinsics),
      base_T_camera_(base_T_camera),
      rules_(rules) {}

FrameCheck RcmSession::add_frame(const GrayImageView& image, std::string name) {
  Detection detection = detect_trainer_board(image, board_);
  if (auto refusal = detail::check_count(static_cast<int>(detection.markers.size()), rules_.min_markers,
                                         "markers", "uncover the lid's markers")) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  if (auto refusal = detail::check_sharpness(detection.sharpness, rules_.min_sharpness)) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  auto pose = trainer_board_pose(detection, board_, intrinsics_, rules_.min_markers);
  if (!pose) {
    return detail::refuse({FrameVerdict::no_pose, "no board pose: " + pose.error().message},
                          std::move(detection), refused_, last_reason_);
  }
  if (!kept_.empty()) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& frame : kept_) poses.push_back(frame.cam_T_board);
    const Eigen::Isometry3d centre = detail::median_pose(poses);
    const double moved = (pose->cam_T_board.translation() - centre.translation()).norm();
    const double turned = detail::angle_between(pose->cam_T_board.linear(), centre.linear());
    if (moved > rules_.solve.outlier_translation) {
      return detail::refuse({FrameVerdict::inconsistent,
                             "board moved: " + detail::number(moved * 1000.0, 1) +
                                 " mm from the other frames (limit " +
                                 detail::number(rules_.solve.outlier_translation * 1000.0, 1) +
                                 " mm): keep the lid and the camera still, or start again"},
                            std::move(detection), refused_, last_reason_);
    }
    if (turned > rules_.solve.outlier_rotation) {
      return detail::refuse({FrameVerdict::inconsistent,
                             "board turned: " + detail::number(turned * kDeg, 2) +
                                 "° from the other frames (limit " +
                                 detail::number(rules_.solve.outlier_rotation * kDeg, 2) +
                                 "°): keep the lid and the camera still, or start again"},
                            std::move(detection), refused_, last_reason_);
    }
  }
  FrameCheck check;
  check.verdict = FrameVerdict::kept;
  check.pose = pose.value();
  check.detection = std::move(detection);
  kept_.push_back(pose.value());
  names_.push_back(std::move(name));
  return check;
}

SessionProgress RcmSession::progress() const {
  SessionProgress progress;
  progress.frames_kept = static_cast<int>(kept_.size());
  progress.frames_refused = refused_;
  progress.frames_needed = rules_.solve.min_frames;
  progress.coverage = rules_.solve.min_frames <= 0
                          ? 1.0
                          : std::min(1.0, static_cast<double>(kept_.size()) / rules_.solve.min_frames);
  progress.last_reason = last_reason_;
  return progress;
}

Expected<RcmResult> RcmSession::solve(UnixMillis now) const {
  auto solved = solve_rcm(kept_, board_, base_T_camera_, intrinsics_, rules_.solve);
  if (!solved) return solved.error();
  RcmResult result = std::move(solved).value();
  result.inputs = names_;
  result.time = now;
  return result;
}

void RcmSession::clear() {
  kept_.clear();
  names_.clear();
  refused_ = 0;
  last_reason_.clear();
}

}  // namespace lapsurgie::calibration
