#pragma once
// A calibration being captured, frame by frame: each frame is checked and
// either kept or refused with the reason a technician can act on (too few
// markers, blurred, inconsistent with the others, the same view again),
// with progress (frames kept, coverage) and a solve at the end. The
// wizards and lapsurgie-calib both run these; one thread at a time.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/calibration/results.hpp"
#include "lapsurgie/calibration/solvers.hpp"

namespace lapsurgie::calibration {

enum class FrameVerdict {
  kept,
  too_few_markers,   ///< fewer markers / corners than the rule
  blurred,           ///< sharpness under the rule
  inconsistent,      ///< pose far from the others (RCM), or robot moved (registration)
  duplicate_view,    ///< too close to a view already kept
  no_pose,           ///< the pose could not be solved
};
std::string_view to_string(FrameVerdict verdict);

struct FrameCheck {
  FrameVerdict verdict = FrameVerdict::no_pose;
  std::string reason;     ///< for people: "3 markers seen, 4 needed"; empty when kept
  Detection detection;    ///< what was found (drawn by the wizard)
  std::optional<ViewPose> pose;  ///< when solved
  [[nodiscard]] bool kept() const { return verdict == FrameVerdict::kept; }
};

struct SessionProgress {
  int frames_kept = 0;
  int frames_refused = 0;
  int frames_needed = 0;   ///< the rule's minimum
  double coverage = 0.0;   ///< 0–1: image cells (intrinsics), rotation range / rule (registration), frames (RCM)
  std::string last_reason; ///< the last refusal's reason
};

struct IntrinsicsRules {
  int min_frames = 15;
  int min_corners = 8;
  double min_sharpness = 25.0;     ///< Detection::sharpness around the board
  double min_view_change_px = 20;  ///< mean corner motion from every kept view
  double min_coverage = 0.5;       ///< of the image's 8×6 cells
  double max_rms_reprojection_px = 0.5;
};

class IntrinsicsSession {
 public:
  IntrinsicsSession(std::string camera, CharucoBoardSpec board, IntrinsicsRules rules = {});
  FrameCheck add_frame(const GrayImageView& image, std::string name);
  [[nodiscard]] SessionProgress progress() const;
  /// Refused below min_frames or min_coverage, or over max_rms_reprojection_px.
  [[nodiscard]] Expected<IntrinsicsResult> solve(UnixMillis now) const;
  [[nodiscard]] const CharucoBoardSpec& board() const { return board_; }
  void clear();

 private:
  std::string camera_;
  CharucoBoardSpec board_;
  IntrinsicsRules rules_;
  int width_ = 0;
  int height_ = 0;
  std::vector<Detection> kept_;
  std::vector<std::string> names_;
  int refused_ = 0;
  std::string last_reason_;
};

struct RcmCaptureRules {
  int min_markers = 4;
  double min_sharpness = 25.0;     ///< Detection::sharpness
  RcmRules solve;
};

class RcmSession {
 public:
  RcmSession(TrainerBoardSpec board, CameraIntrinsics intrinsics, Eigen::Isometry3d base_T_camera,
             RcmCaptureRules rules = {});
  FrameCheck add_frame(const GrayImageView& image, std::string name);
  [[nodiscard]] SessionProgress progress() const;
  [[nodiscard]] Expected<RcmResult> solve(UnixMillis now) const;
  [[nodiscard]] const TrainerBoardSpec& board() const { return board_; }
  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  [[nodiscard]] const Eigen::Isometry3d& base_T_camera() const { return base_T_camera_; }
  void clear();

 private:
  TrainerBoardSpec board_;
  CameraIntrinsics intrinsics_;
  Eigen::Isometry3d base_T_camera_;
  RcmCaptureRules rules_;
  std::vector<ViewPose> kept_;
  std::vector<std::string> names_;
  int refused_ = 0;
  std::string last_reason_;
};

struct RegistrationCaptureRules {
  int min_corners = 8;
  double min_sharpness = 25.0;     ///< Detection::sharpness
  double min_pose_change = 0.087;       ///< rad (5°) from every kept gripper orientation…
  double min_position_change = 0.005;   ///< …or m from every kept position
  /// The rotation the robot reports between two captures and the one the
  /// camera sees must agree (the angle is independent of the unknowns);
  /// a capture off by more than this from the median of the kept ones is
  /// refused as inconsistent (the tool moved, or the arm's pose is stale).
  double max_motion_mismatch = 0.035;   ///< rad (2°)
  RegistrationRules solve;
};

class RegistrationSession {
 public:
  RegistrationSession(CharucoBoardSpec target, CameraIntrinsics intrinsics,
                      RegistrationCaptureRules rules = {});
  /// `base_T_gripper` is where the robot says the target's tool is when the
  /// image was taken (the caller makes sure the tool was still).
  FrameCheck add_frame(const GrayImageView& image, const Eigen::Isometry3d& base_T_gripper,
                       std::string name);
  [[nodiscard]] SessionProgress progress() const;
  [[nodiscard]] Expected<RegistrationResult> solve(UnixMillis now) const;
  [[nodiscard]] const CharucoBoardSpec& target() const { return target_; }
  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  void clear();

 private:
  CharucoBoardSpec target_;
  CameraIntrinsics intrinsics_;
  RegistrationCaptureRules rules_;
  std::vector<HandEyeSample> kept_;
  std::vector<std::string> names_;
  int refused_ = 0;
  std::string last_reason_;
};

}  // namespace lapsurgie::calibration
