// Grey images and the pinhole camera (image.hpp).
#include "lapsurgie/calibration/image.hpp"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "calibration/opencv_bridge.hpp"

namespace lapsurgie::calibration {

GrayImage copy_of(const GrayImageView& view) {
  GrayImage image;
  if (view.pixels == nullptr || view.width <= 0 || view.height <= 0 || view.stride < view.width) {
    return image;
  }
  image.width = view.width;
  image.height = view.height;
  image.pixels.resize(static_cast<std::size_t>(view.width) * static_cast<std::size_t>(view.height));
  for (int row = 0; row < view.height; ++row) {
    std::memcpy(image.pixels.data() + static_cast<std::size_t>(row) * view.width,
                view.pixels + static_cast<std::size_t>(row) * view.stride,
                static_cast<std::size_t>(view.width));
  }
  return image;
}

Eigen::Matrix3d CameraIntrinsics::camera_matrix() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

std::string find_intrinsics_violation(const CameraIntrinsics& intrinsics) {
  std::ostringstream why;
  if (intrinsics.width <= 0 || intrinsics.height <= 0) {
    why << "image size must be > 0 px (got " << intrinsics.width << "×" << intrinsics.height << ")";
  } else if (!std::isfinite(intrinsics.fx) || !std::isfinite(intrinsics.fy) || intrinsics.fx <= 0.0 ||
             intrinsics.fy <= 0.0) {
    why << "focal length must be > 0 px (got fx " << intrinsics.fx << ", fy " << intrinsics.fy << ")";
  } else if (!std::isfinite(intrinsics.cx) || !std::isfinite(intrinsics.cy) || intrinsics.cx < 0.0 ||
             intrinsics.cy < 0.0 || intrinsics.cx > intrinsics.width ||
             intrinsics.cy > intrinsics.height) {
    why << "principal point must lie in the " << intrinsics.width << "×" << intrinsics.height
        << " px image (got " << intrinsics.cx << ", " << intrinsics.cy << ")";
  } else if (!std::all_of(intrinsics.distortion.begin(), intrinsics.distortion.end(),
                          [](double k) { return std::isfinite(k); })) {
    why << "distortion coefficients must be finite";
  }
  return why.str();
}

std::vector<Eigen::Vector2d> project_points(const CameraIntrinsics& intrinsics,
                                            const std::vector<Eigen::Vector3d>& cam_p) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2d> pixels(cam_p.size(), Eigen::Vector2d{kNaN, kNaN});
  std::vector<cv::Point3d> in_front;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < cam_p.size(); ++i) {
    if (cam_p[i].allFinite() && cam_p[i].z() > 0.0) {
      in_front.emplace_back(cam_p[i].x(), cam_p[i].y(), cam_p[i].z());
      index.push_back(i);
    }
  }
  if (in_front.empty()) return pixels;
  std::vector<cv::Point2d> projected;
  const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
  cv::projectPoints(in_front, zero, zero, detail::camera_matrix_of(intrinsics),
                    detail::distortion_of(intrinsics), projected);
  for (std::size_t i = 0; i < index.size(); ++i) {
    pixels[index[i]] = {projected[i].x, projected[i].y};
  }
  return pixels;
}

}  // namespace lapsurgie::calibration
