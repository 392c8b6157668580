#include "calibration/opencv_bridge.hpp"

#include <opencv2/calib3d.hpp>

#include <array>
#include <utility>

namespace lapsurgie::calibration::detail {

namespace {
using cv::aruco::PREDEFINED_DICTIONARY_NAME;
constexpr std::array<std::pair<std::string_view, PREDEFINED_DICTIONARY_NAME>, 21> kDictionaries{{
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
}};
}  // namespace

cv::Ptr<cv::aruco::Dictionary> dictionary_named(std::string_view name) {
  for (const auto& [known, id] : kDictionaries) {
    if (known == name) return cv::aruco::getPredefinedDictionary(id);
  }
  return {};
}

cv::Mat as_mat(const GrayImageView& view) {
  // cv::Mat has no const view; nothing here writes through it.
  return {view.height, view.width, CV_8UC1, const_cast<std::uint8_t*>(view.pixels),
          static_cast<std::size_t>(view.stride)};
}

cv::Mat camera_matrix_of(const CameraIntrinsics& intrinsics) {
  return (cv::Mat_<double>(3, 3) << intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy,
          intrinsics.cy, 0.0, 0.0, 1.0);
}

cv::Mat distortion_of(const CameraIntrinsics& intrinsics) {
  cv::Mat coefficients(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) coefficients.at<double>(0, i) = intrinsics.distortion[i];
  return coefficients;
}

Eigen::Isometry3d pose_from(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat rotation;
  cv::Rodrigues(rvec, rotation);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = rotation.at<double>(r, c);
    pose.translation()(r) = tvec.at<double>(r);
  }
  return pose;
}

void rvec_tvec_of(const Eigen::Isometry3d& pose, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat rotation(3, 3, CV_64F);
  tvec.create(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation.at<double>(r, c) = pose.linear()(r, c);
    tvec.at<double>(r) = pose.translation()(r);
  }
  cv::Rodrigues(rotation, rvec);
}

cv::Point3f to_cv(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

cv::Point2f to_cv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

cv::Ptr<cv::aruco::CharucoBoard> charuco_board_of(const CharucoBoardSpec& board) {
  auto dictionary = dictionary_named(board.dictionary);
  if (dictionary.empty()) return {};
  auto charuco = cv::aruco::CharucoBoard::create(
      board.squares_x, board.squares_y, static_cast<float>(board.square_length),
      static_cast<float>(board.marker_length), dictionary);
  // create() numbers the markers 0…n−1; ours start at first_marker_id.
  for (std::size_t i = 0; i < charuco->ids.size(); ++i) {
    charuco->ids[i] = board.first_marker_id + static_cast<int>(i);
  }
  return charuco;
}

bool is_finite(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

}  // namespace lapsurgie::calibration::detail
