// A target's pose in one image (solvers.hpp): planar PnP (IPPE) on every
// point at once, then Levenberg–Marquardt on the reprojection error.
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <set>
#include <sstream>

#include "calibration/opencv_bridge.hpp"
#include "lapsurgie/calibration/solvers.hpp"

namespace lapsurgie::calibration {

namespace {

Expected<ViewPose> solve_planar_pose(ViewPose pose, const CameraIntrinsics& intrinsics) {
  if (const std::string why = find_intrinsics_violation(intrinsics); !why.empty()) {
    return Error{"camera intrinsics unusable: " + why};
  }
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (std::size_t i = 0; i < pose.pixels.size(); ++i) {
    object.push_back(detail::to_cv(pose.board_p_points[i]));
    image.push_back(detail::to_cv(pose.pixels[i]));
  }
  const cv::Mat camera = detail::camera_matrix_of(intrinsics);
  const cv::Mat distortion = detail::distortion_of(intrinsics);
  cv::Mat rvec;
  cv::Mat tvec;
  if (!cv::solvePnP(object, image, camera, distortion, rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
    return Error{"the pose could not be solved from the points seen"};
  }
  cv::solvePnPRefineLM(object, image, camera, distortion, rvec, tvec);
  pose.cam_T_board = detail::pose_from(rvec, tvec);
  if (!detail::is_finite(pose.cam_T_board) || pose.cam_T_board.translation().z() <= 0.0) {
    return Error{"the pose solved is not in front of the camera"};
  }
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, camera, distortion, projected);
  double squares = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const cv::Point2f d = projected[i] - image[i];
    squares += static_cast<double>(d.dot(d));
  }
  pose.points_used = static_cast<int>(image.size());
  pose.rms_reprojection_px = std::sqrt(squares / static_cast<double>(image.size()));
  return pose;
}

}  // namespace

Expected<ViewPose> trainer_board_pose(const Detection& detection, const TrainerBoardSpec& board,
                                      const CameraIntrinsics& intrinsics, int min_markers) {
  ViewPose pose;
  for (const auto& seen : detection.markers) {
    const BoardMarker* marker = board.marker(seen.id);
    if (marker == nullptr) continue;
    pose.ids.push_back(seen.id);
    const auto corners = marker->corners();
    for (std::size_t c = 0; c < 4; ++c) {
      pose.board_p_points.push_back(corners[c]);
      pose.pixels.push_back(seen.corners_px[c]);
    }
  }
  const int needed = std::max(min_markers, 1);
  if (static_cast<int>(pose.ids.size()) < needed) {
    std::ostringstream why;
    why << pose.ids.size() << (pose.ids.size() == 1 ? " marker" : " markers") << " seen, " << needed
        << " needed";
    return Error{why.str()};
  }
  return solve_planar_pose(std::move(pose), intrinsics);
}

Expected<ViewPose> charuco_pose(const Detection& detection, const CharucoBoardSpec& board,
                                const CameraIntrinsics& intrinsics) {
  constexpr int kMinCorners = 6;
  ViewPose pose;
  std::set<int> rows;
  std::set<int> columns;
  for (const auto& corner : detection.corners) {
    if (corner.id < 0 || corner.id >= board.corner_count()) continue;
    pose.ids.push_back(corner.id);
    pose.board_p_points.push_back(board.corner(corner.id));
    pose.pixels.push_back(corner.pixel);
    rows.insert(corner.id / (board.squares_x - 1));
    columns.insert(corner.id % (board.squares_x - 1));
  }
  if (static_cast<int>(pose.ids.size()) < kMinCorners) {
    std::ostringstream why;
    why << pose.ids.size() << " target corners seen, " << kMinCorners << " needed";
    return Error{why.str()};
  }
  if (rows.size() < 2 || columns.size() < 2) {
    return Error{"the corners seen lie on one line: show more of the target"};
  }
  return solve_planar_pose(std::move(pose), intrinsics);
}

}  // namespace lapsurgie::calibration
