#pragma once
// Images of the calibration targets with known truth, for tests and
// benchmarks: a camera (with its lens distortion) looking at a planar board
// at a known pose, rendered per pixel (each pixel's ray through the lens
// model meets the board plane; 2×2 supersampled), then blurred, occluded
// and noised as asked. White paper, black ink, a mid-grey background.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::calibration {

struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

struct ImageEffects {
  double noise_sigma = 0.0;          ///< grey levels, Gaussian, per pixel
  double blur_sigma_px = 0.0;        ///< Gaussian blur
  std::optional<PixelRect> occluder; ///< filled with the background grey (a hand, a tool)
  std::uint32_t seed = 1;            ///< for the noise
};

/// The ChArUco board at cam_T_board seen by the camera.
GrayImage render_charuco_view(const CharucoBoardSpec& board, const CameraIntrinsics& camera,
                              const Eigen::Isometry3d& cam_T_board, const ImageEffects& effects = {});

/// The trainer board's markers (on a light lid, ports as dark discs) at cam_T_board.
GrayImage render_trainer_board_view(const TrainerBoardSpec& board, const CameraIntrinsics& camera,
                                    const Eigen::Isometry3d& cam_T_board,
                                    const ImageEffects& effects = {});

}  // namespace lapsurgie::calibration
