// Camera intrinsics from ChArUco views (solvers.hpp): OpenCV's
// calibrateCameraCharuco with its standard deviations and per-view errors.
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "calibration/opencv_bridge.hpp"
#include "calibration/pose_statistics.hpp"
#include "lapsurgie/calibration/solvers.hpp"

namespace lapsurgie::calibration {

namespace {
constexpr int kMinCornersPerView = 6;
constexpr int kMinViews = 3;
}  // namespace

Expected<IntrinsicsResult> solve_intrinsics(const std::vector<Detection>& views,
                                            const CharucoBoardSpec& board, int image_width,
                                            int image_height) {
  const auto charuco = detail::charuco_board_of(board);
  if (charuco.empty()) return Error{"unknown marker dictionary \"" + board.dictionary + "\""};
  if (image_width <= 0 || image_height <= 0) return Error{"image size must be > 0 px"};
  if (static_cast<int>(views.size()) < kMinViews) {
    std::ostringstream why;
    why << views.size() << " views, at least " << kMinViews << " needed";
    return Error{why.str()};
  }
  std::vector<cv::Mat> corners;
  std::vector<cv::Mat> ids;
  std::vector<Eigen::Vector2d> all_pixels;
  for (std::size_t v = 0; v < views.size(); ++v) {
    cv::Mat view_corners(0, 1, CV_32FC2);
    cv::Mat view_ids(0, 1, CV_32SC1);
    for (const auto& corner : views[v].corners) {
      if (corner.id < 0 || corner.id >= board.corner_count()) continue;
      view_corners.push_back(detail::to_cv(corner.pixel));
      view_ids.push_back(corner.id);
      all_pixels.push_back(corner.pixel);
    }
    if (view_corners.rows < kMinCornersPerView) {
      std::ostringstream why;
      why << "view " << v + 1 << " has " << view_corners.rows << " board corners, "
          << kMinCornersPerView << " needed";
      return Error{why.str()};
    }
    corners.push_back(view_corners);
    ids.push_back(view_ids);
  }
  cv::Mat camera;
  cv::Mat distortion;
  cv::Mat deviations;
  cv::Mat per_view;
  std::vector<cv::Mat> rvecs;
  std::vector<cv::Mat> tvecs;
  double rms = 0.0;
  try {
    rms = cv::aruco::calibrateCameraCharuco(corners, ids, charuco, cv::Size(image_width, image_height),
                                            camera, distortion, rvecs, tvecs, deviations,
                                            cv::noArray(), per_view);
  } catch (const cv::Exception& failure) {
    return Error{std::string("the intrinsics solve failed: ") + failure.what()};
  }
  IntrinsicsResult result;
  CameraIntrinsics& k = result.intrinsics;
  k.width = image_width;
  k.height = image_height;
  k.fx = camera.at<double>(0, 0);
  k.fy = camera.at<double>(1, 1);
  k.cx = camera.at<double>(0, 2);
  k.cy = camera.at<double>(1, 2);
  for (int i = 0; i < 5 && i < static_cast<int>(distortion.total()); ++i) {
    k.distortion[static_cast<std::size_t>(i)] = distortion.at<double>(i);
  }
  if (!std::isfinite(rms)) return Error{"the intrinsics solve did not converge"};
  if (const std::string why = find_intrinsics_violation(k); !why.empty()) {
    return Error{"the intrinsics solved are unusable: " + why};
  }
  result.rms_reprojection_px = rms;
  for (int i = 0; i < per_view.rows; ++i) {
    result.max_frame_rms_px = std::max(result.max_frame_rms_px, per_view.at<double>(i));
  }
  for (int i = 0; i < 4 && i < deviations.rows; ++i) {
    result.stddev_px[static_cast<std::size_t>(i)] = deviations.at<double>(i);
  }
  result.frames_used = static_cast<int>(views.size());
  result.corners_used = static_cast<int>(all_pixels.size());
  result.coverage = detail::image_coverage(all_pixels, image_width, image_height);
  result.board = board.source;
  return result;
}

}  // namespace lapsurgie::calibration
