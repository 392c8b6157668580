#pragma once
// Finding the targets in one grey image (OpenCV aruco): markers, the ChArUco
// board's chessboard corners (sub-pixel), and a sharpness figure. Pure
// functions; safe to call from any thread.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::calibration {

struct DetectedMarker {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners_px{};  ///< OpenCV's order
};

struct DetectedCorner {
  int id = 0;                   ///< ChArUco inner-corner id
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct Detection {
  std::vector<DetectedMarker> markers;   ///< of the board's dictionary (and id range)
  std::vector<DetectedCorner> corners;   ///< ChArUco corners (empty for a trainer board)
  /// Variance of the Laplacian over the markers' bounding box (0 without markers),
  /// of the image smoothed by σ = 1 px first so that sensor noise is not taken
  /// for detail: the blur figure the sessions compare with their rule. On the
  /// synthetic views: ≈ 95 sharp, 35–55 at blur σ 0.8–1.2 px, < 20 at σ ≥ 2 px.
  double sharpness = 0.0;
};

/// Markers of the trainer board's dictionary whose ids belong to the board,
/// refined to sub-pixel corners.
Detection detect_trainer_board(const GrayImageView& image, const TrainerBoardSpec& board);

/// Markers of the ChArUco board (its id range), then its inner corners
/// interpolated with the intrinsics when given (better near the edges).
Detection detect_charuco(const GrayImageView& image, const CharucoBoardSpec& board,
                         const CameraIntrinsics* intrinsics = nullptr);

/// The same figure over the whole image (for messages and tests).
double image_sharpness(const GrayImageView& image);

}  // namespace lapsurgie::calibration
