#pragma once
// The calibration targets and the outside of the trainer box as renderer
// faces (private to core/sim/endoscope_renderer*.cpp): printed sheets are
// precomputed once in their own 2-D frame, then placed each frame.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "endoscope_renderer_geometry.hpp"
#include "lapsurgie/calibration/boards.hpp"

namespace lapsurgie::sim::render {

/// A convex patch of ink or paper on a sheet, in the sheet's frame (z = 0).
struct PrintedPatch {
  std::array<Eigen::Vector2d, kMaxFaceVertices> sheet_p{};
  int count = 4;
  Rgb albedo;
  std::uint8_t decal = 1;  ///< > 0: drawn after the sheet, in this order
};
using PrintedSheet = std::vector<PrintedPatch>;

/// The trainer board on the lid: quiet zones, markers (black square, white
/// bit cells) and the ports as dark discs (16-gons).
PrintedSheet print_trainer_board(const calibration::TrainerBoardSpec& board);
/// The ChArUco board: black squares, markers.
PrintedSheet print_charuco_board(const calibration::CharucoBoardSpec& board);

/// Places `print` on face `sheet` whose frame is `base_T_sheet`.
void add_print(FaceBuilder& builder, int sheet, const Eigen::Isometry3d& base_T_sheet,
               const PrintedSheet& print);

/// The outside of the trainer box: its outer walls and the opaque lid with
/// the trainer board printed on it (board frame base_T_board).
void add_box_exterior(FaceBuilder& builder, const TrainerBox& box, const PrintedSheet& lid_print);

/// The tip target's plate (white, printed face towards board +z, grey back)
/// with the ChArUco board printed on it.
void add_tip_target(FaceBuilder& builder, const Eigen::Isometry3d& base_T_target,
                    const calibration::CharucoBoardSpec& board, const PrintedSheet& print);

/// The robot's hand holding the instrument: a block at the wrist and the
/// handle from the wrist to handle 2.
void add_hand(FaceBuilder& builder, const ArmScene& arm);

/// Faces these add at most (to reserve once).
std::size_t print_face_count(const PrintedSheet& print);

}  // namespace lapsurgie::sim::render
