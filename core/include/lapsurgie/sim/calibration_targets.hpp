#pragma once
// The calibration targets as the simulator prints them: the trainer board's
// ArUco markers on the trainer box's lid (RCM, seen by the calibration
// camera) and the small ChArUco target rigid with the RIGHT instrument's tip
// frame (registration and intrinsics, seen by the endoscope). The
// definitions are calibration/boards.hpp's types with the values of the
// shipped resources/calibration/ files, built here in code so that the
// simulator does not depend on the calibration library.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::sim {

/// DICT_4X4_50, ids 10–17, 30 mm markers at (mm) (−100, −105), (0, −105),
/// (100, −105), (−100, 105), (0, 105), (100, 105), (−100, 0), (100, 0);
/// ports left (0, 60, 0) mm, right (0, −60, 0) mm.
const calibration::TrainerBoardSpec& simulated_trainer_board();

/// DICT_4X4_50, 5×4 squares of 6 mm, markers 4.5 mm, first id 0.
const calibration::CharucoBoardSpec& simulated_tip_target();

/// Diameter of a port's dark disc printed on the lid, m.
inline constexpr double kPortDiskDiameter = 0.016;
/// White paper around the ChArUco board on the tip target's plate, m.
inline constexpr double kTipTargetMargin = 0.003;
/// White quiet zone around each lid marker, in marker cells.
inline constexpr double kQuietZoneCells = 1.5;

/// The marker's corners in the board frame (z = 0), OpenCV's order, as
/// calibration/boards.hpp defines them (first corner at (−s/2, +s/2) in the
/// marker's own axes).
std::array<Eigen::Vector3d, 4> marker_corners(const calibration::BoardMarker& marker);

/// A marker as printed: side × side cells with the black border, row 0 at
/// the top as printed (corner 0 → corner 3), column 0 at the left (corner 0 →
/// corner 1); 1 = black ink. Empty when the dictionary or id is unknown.
struct MarkerCells {
  int side = 0;
  std::vector<std::uint8_t> black;  ///< row-major
  [[nodiscard]] bool ink(int row, int column) const {
    return black[static_cast<std::size_t>(row * side + column)] != 0;
  }
};
MarkerCells marker_cells(std::string_view dictionary, int id);

/// A marker of a ChArUco board with its corners in the board frame (OpenCV's
/// CharucoBoard geometry, ids offset by first_marker_id).
struct PrintedMarker {
  int id = 0;
  std::array<Eigen::Vector3d, 4> board_p_corners{};
};
std::vector<PrintedMarker> charuco_markers(const calibration::CharucoBoardSpec& board);
/// The chessboard's black squares: their corner nearest the board origin.
std::vector<Eigen::Vector2d> charuco_black_squares(const calibration::CharucoBoardSpec& board);

/// The board-frame normal of the printed side (towards a viewer who sees the
/// board as printed). OpenCV 4.6 as shipped in Debian 12 lays its ChArUco
/// boards out with y down as printed, so this is −z there.
Eigen::Vector3d charuco_printed_side(const calibration::CharucoBoardSpec& board);

/// gripper_T_target: the target's board frame in the right tip frame. The
/// plate sits 30 mm along the tip's y axis (beside the jaws, clear of the
/// shaft), turned so that at the right arm's neutral tip its printed face
/// looks at the endoscope, upright in the image.
Eigen::Isometry3d tip_target_mount(const TrainerBox& box);

/// Where the tip target is with the right arm at `right_tip`.
Eigen::Isometry3d base_T_tip_target(const TrainerBox& box, const Eigen::Isometry3d& right_tip);

}  // namespace lapsurgie::sim
