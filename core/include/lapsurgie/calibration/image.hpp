#pragma once
// What calibration sees: an 8-bit grey image (the Y plane of an I420 frame
// is one, without a copy) and a pinhole camera with OpenCV's lens model.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lapsurgie::calibration {

/// A view of 8-bit grey pixels; never owns them.
struct GrayImageView {
  const std::uint8_t* pixels = nullptr;
  int width = 0;   ///< px
  int height = 0;  ///< px
  int stride = 0;  ///< bytes per row, ≥ width
};

/// An owned grey image (tests, the CLI's image files, the wizards' captures).
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, stride = width
  [[nodiscard]] GrayImageView view() const { return {pixels.data(), width, height, width}; }
};

/// A copy of a view (the wizards keep captured frames).
GrayImage copy_of(const GrayImageView& view);

/// Pinhole intrinsics with OpenCV's distortion model (k1, k2, p1, p2, k3), px.
struct CameraIntrinsics {
  int width = 0;   ///< image size the intrinsics belong to, px
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  std::array<double, 5> distortion{0.0, 0.0, 0.0, 0.0, 0.0};  ///< k1 k2 p1 p2 k3

  [[nodiscard]] Eigen::Matrix3d camera_matrix() const;
};

/// Why the intrinsics are not usable ("focal length must be > 0 px (got -3)"),
/// empty when they are.
[[nodiscard]] std::string find_intrinsics_violation(const CameraIntrinsics& intrinsics);

/// Pixels of points given in the camera's optical frame (x right, y down, z
/// forward), through the lens model; points with z ≤ 0 give NaN pixels.
std::vector<Eigen::Vector2d> project_points(const CameraIntrinsics& intrinsics,
                                            const std::vector<Eigen::Vector3d>& cam_p);

}  // namespace lapsurgie::calibration
