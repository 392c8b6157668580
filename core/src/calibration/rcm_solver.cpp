// The ports → RCM in the base frame from N frames of the static trainer
// board (solvers.hpp): frames far from the median pose are left out, the
// rest averaged, the ports carried through the mean pose.
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "calibration/opencv_bridge.hpp"
#include "calibration/pose_statistics.hpp"
#include "lapsurgie/calibration/solvers.hpp"

namespace lapsurgie::calibration {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string mm(double metres) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << metres * 1000.0 << " mm";
  return text.str();
}

std::string px(double pixels) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << pixels << " px";
  return text.str();
}

}  // namespace

Expected<RcmResult> solve_rcm(const std::vector<ViewPose>& frames, const TrainerBoardSpec& board,
                              const Eigen::Isometry3d& base_T_camera,
                              const CameraIntrinsics& intrinsics, const RcmRules& rules) {
  if (const std::string why = find_intrinsics_violation(intrinsics); !why.empty()) {
    return Error{"calibration camera intrinsics unusable: " + why};
  }
  if (!detail::is_finite(base_T_camera)) return Error{"the calibration camera's pose is not finite"};
  const int needed = std::max(rules.min_frames, 1);
  if (static_cast<int>(frames.size()) < needed) {
    std::ostringstream why;
    why << frames.size() << " frames, " << needed << " needed";
    return Error{why.str()};
  }
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!detail::is_finite(frames[i].cam_T_board)) {
      return Error{"frame " + std::to_string(i + 1) + ": the board pose is not finite"};
    }
    poses.push_back(frames[i].cam_T_board);
  }

  const Eigen::Isometry3d centre = detail::median_pose(poses);
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double moved = (poses[i].translation() - centre.translation()).norm();
    const double turned = detail::angle_between(poses[i].linear(), centre.linear());
    if (moved <= rules.outlier_translation && turned <= rules.outlier_rotation) used.push_back(i);
  }
  if (static_cast<int>(used.size()) < needed) {
    std::ostringstream why;
    why << "only " << used.size() << " of " << frames.size()
        << " frames agree on the board pose (within " << mm(rules.outlier_translation) << " and "
        << std::setprecision(2) << rules.outlier_rotation * kDeg << "°), " << needed
        << " needed: keep the board and the camera still";
    return Error{why.str()};
  }

  RcmResult result;
  std::vector<Eigen::Isometry3d> kept;
  double squares = 0.0;
  int points = 0;
  std::set<int> markers;
  for (const std::size_t i : used) {
    kept.push_back(poses[i]);
    squares += frames[i].rms_reprojection_px * frames[i].rms_reprojection_px * frames[i].points_used;
    points += frames[i].points_used;
    markers.insert(frames[i].ids.begin(), frames[i].ids.end());
  }
  const Eigen::Isometry3d cam_T_board = detail::mean_pose(kept);
  result.base_T_camera = base_T_camera;
  result.base_T_board = base_T_camera * cam_T_board;
  for (const auto arm : teleop::kArms) {
    const std::size_t a = teleop::index_of(arm);
    result.base_p_rcm[a] = result.base_T_board * board.port(arm);
    for (const auto& pose : kept) {
      const Eigen::Vector3d port = base_T_camera * pose * board.port(arm);
      result.port_spread[a] = std::max(result.port_spread[a], (port - result.base_p_rcm[a]).norm());
    }
  }
  for (const auto& pose : kept) {
    result.board_rotation_spread =
        std::max(result.board_rotation_spread, detail::angle_between(pose.linear(), cam_T_board.linear()));
    result.board_translation_spread = std::max(
        result.board_translation_spread, (pose.translation() - cam_T_board.translation()).norm());
  }
  result.rms_reprojection_px = points > 0 ? std::sqrt(squares / points) : 0.0;
  result.frames_used = static_cast<int>(used.size());
  result.frames_rejected = static_cast<int>(frames.size() - used.size());
  result.markers_used = static_cast<int>(markers.size());
  result.intrinsics = intrinsics;
  result.board = board.source;

  if (result.rms_reprojection_px > rules.max_rms_reprojection_px) {
    return Error{"residual " + px(result.rms_reprojection_px) + " over the " +
                 px(rules.max_rms_reprojection_px) +
                 " limit: check the camera intrinsics and the board definition"};
  }
  for (const auto arm : teleop::kArms) {
    const double spread = result.port_spread[teleop::index_of(arm)];
    if (spread > rules.max_port_spread) {
      return Error{std::string(teleop::to_string(arm)) + " port spread " + mm(spread) + " over the " +
                   mm(rules.max_port_spread) + " limit: keep the board and the camera still"};
    }
  }
  return result;
}

}  // namespace lapsurgie::calibration
