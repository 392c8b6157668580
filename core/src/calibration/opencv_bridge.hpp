#pragma once
// Private to core/calibration: conversions between the public Eigen types
// and OpenCV's, and the aruco objects built from our board definitions.

#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <string_view>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::calibration::detail {

/// The predefined dictionary of that name, null when there is none.
cv::Ptr<cv::aruco::Dictionary> dictionary_named(std::string_view name);

/// A read-only cv::Mat over the view's pixels (no copy).
cv::Mat as_mat(const GrayImageView& view);

cv::Mat camera_matrix_of(const CameraIntrinsics& intrinsics);     ///< 3×3 CV_64F
cv::Mat distortion_of(const CameraIntrinsics& intrinsics);        ///< 1×5 CV_64F

/// rvec/tvec (CV_64F 3×1) ↔ the pose they describe (cam_T_object).
Eigen::Isometry3d pose_from(const cv::Mat& rvec, const cv::Mat& tvec);
void rvec_tvec_of(const Eigen::Isometry3d& pose, cv::Mat& rvec, cv::Mat& tvec);

cv::Point3f to_cv(const Eigen::Vector3d& p);
cv::Point2f to_cv(const Eigen::Vector2d& p);

/// The ChArUco board of OpenCV with the spec's marker ids; null for an unknown dictionary.
cv::Ptr<cv::aruco::CharucoBoard> charuco_board_of(const CharucoBoardSpec& board);

/// Whether every number is finite.
bool is_finite(const Eigen::Isometry3d& pose);

}  // namespace lapsurgie::calibration::detail
